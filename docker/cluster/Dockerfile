# A node of a cluster of swarmmap containers for --evaluator mpi: the swarmmap image
# (docker/Dockerfile) with an SSH server, which mpirun on the head uses to start Open MPI's
# daemon on every other node. Build the base image first, from the repository root:
#   docker build -f docker/Dockerfile -t swarmmap .
#   docker/cluster/make-keys.sh          # an SSH key pair for the nodes, in docker/cluster/ssh/
#   docker compose -f docker/cluster/compose.yaml up --build
FROM swarmmap
USER root
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends openssh-server \
 && mkdir -p /run/sshd \
 && rm -rf /var/lib/apt/lists/*
COPY docker/cluster/node.sh /usr/local/bin/swarmmap-node
COPY docker/cluster/hostfile /etc/swarmmap/cluster/hostfile
# sshd runs as the unprivileged swarmmap user, on port 2222 (no root, no port below 1024)
USER swarmmap
ENTRYPOINT ["/usr/local/bin/swarmmap-node"]
