#!/bin/sh
# Makes the SSH key pair the cluster's nodes share (docker/cluster/ssh/, not committed):
# mpirun on the head logs in to the workers with it to start Open MPI's daemons.
set -eu
dir="$(dirname "$0")/ssh"
mkdir -p "$dir"
[ -f "$dir/id_ed25519" ] || ssh-keygen -q -t ed25519 -N '' -C swarmmap-cluster -f "$dir/id_ed25519"
# the containers' swarmmap user reads them
chmod 644 "$dir/id_ed25519" "$dir/id_ed25519.pub"
echo "keys in $dir"
