# swarmmapd in a container. Build from the repository root:
#   docker build -f docker/Dockerfile -t swarmmap .
#   docker run --rm -p 127.0.0.1:8080:8080 -v swarmmap-data:/data swarmmap
# The server listens on all interfaces inside the container (its own network namespace); publish
# the port on 127.0.0.1 as above unless you mean to expose it. It needs a token there: the first
# start writes one to /data/token and prints it (docker logs), or give your own with
#   -e SWARMMAP_TOKEN_FILE=/run/secrets/swarmmap_token (a file of >= 16 characters); extra
# arguments go to swarmmapd (e.g. --auth-reads to require the token for reads too). DDS stays on the container's
# loopback unless CYCLONEDDS_URI names another configuration (e.g. with --network host).
# The image also holds Open MPI's mpirun for --evaluator mpi; docker/cluster/ makes a cluster of
# such containers.

FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# the dependency list lives in one place: scripts/setup-deps
COPY scripts/setup-deps scripts/setup-deps
RUN scripts/setup-deps && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWARM_BUILD_TESTS=OFF \
 && cmake --build build -j "$(nproc)" --target swarmmap swarmmapd \
 && scripts/web-deps

FROM debian:12-slim
ENV DEBIAN_FRONTEND=noninteractive
# runtime libraries only
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends \
      libbullet3.24 libpng16-16 libsqlite3-0 libcpp-httplib0.11 libddsc0debian libosmesa6 \
      libpagmo8 libboost-serialization1.74.0 libtbb12 libenki2 curl \
      libopenmpi3 openmpi-bin openssh-client libzstd1 liblz4-1 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --create-home --home-dir /data swarmmap
COPY --from=build /src/build/swarmmap /src/build/swarmmapd /usr/local/bin/
COPY --from=build /src/configs /etc/swarmmap
COPY --from=build /src/docker/entrypoint.sh /usr/local/bin/swarmmap-entrypoint
# the dashboard: its pages and the vendored chart library, without the npm tree
COPY --from=build /src/web/index.html /src/web/job.html /src/web/compare.html /usr/share/swarmmap/web/
COPY --from=build /src/web/css /usr/share/swarmmap/web/css
COPY --from=build /src/web/js /usr/share/swarmmap/web/js
COPY --from=build /src/web/vendor /usr/share/swarmmap/web/vendor
USER swarmmap
VOLUME /data
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=3s CMD ["curl", "-fsS", "http://127.0.0.1:8080/healthz"]
ENTRYPOINT ["/usr/local/bin/swarmmap-entrypoint"]
