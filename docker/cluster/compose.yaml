# Four swarmmap containers as an MPI cluster: swarmmapd's rank 0 on `head` (the API on
# 127.0.0.1:8080 of the Docker host), one worker rank on each of node1..node3 (all their cores).
# From the repository root:
#   docker build -f docker/Dockerfile -t swarmmap .
#   docker/cluster/make-keys.sh
#   docker compose -f docker/cluster/compose.yaml up --build
# The head prints the API token; jobs submitted there are evaluated on the three nodes. On real
# machines the same image and hostfile work with the nodes' host names (README: distributed
# evaluation, for the ports to open).
x-node: &node
  build:
    context: ../..
    dockerfile: docker/cluster/Dockerfile
  image: swarmmap-cluster
  volumes:
    - ./ssh:/run/swarmmap-ssh:ro
  networks: [cluster]
services:
  head:
    <<: *node
    hostname: head
    environment:
      SWARMMAP_ROLE: head
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - ./ssh:/run/swarmmap-ssh:ro
      - head-data:/data
    depends_on: [node1, node2, node3]
  node1:
    <<: *node
    hostname: node1
  node2:
    <<: *node
    hostname: node2
  node3:
    <<: *node
    hostname: node3
networks:
  cluster: {}
volumes:
  head-data: {}
