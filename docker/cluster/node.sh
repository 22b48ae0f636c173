#!/bin/sh
# A cluster node's entry point. Every node runs an SSH server (port 2222, the swarmmap user,
# key only) so that mpirun can start Open MPI's daemon there. The head (SWARMMAP_ROLE=head)
# then starts swarmmapd under mpirun: rank 0 (the server) on the head, one worker rank per
# slot of the hostfile on the workers. Extra arguments go to swarmmapd.
set -eu
ssh_dir=/data/.ssh
mkdir -p "$ssh_dir" /data/sshd
chmod 700 "$ssh_dir"
# the mounted key pair (docker/cluster/ssh, made by make-keys.sh), readable by us only
cp /run/swarmmap-ssh/id_ed25519 /run/swarmmap-ssh/id_ed25519.pub "$ssh_dir"/
cp /run/swarmmap-ssh/id_ed25519.pub "$ssh_dir"/authorized_keys
chmod 600 "$ssh_dir"/id_ed25519 "$ssh_dir"/authorized_keys
cat > "$ssh_dir"/config <<CONFIG
Host *
  Port 2222
  IdentityFile $ssh_dir/id_ed25519
  StrictHostKeyChecking accept-new
  UserKnownHostsFile $ssh_dir/known_hosts
CONFIG
[ -f /data/sshd/host_key ] || ssh-keygen -q -t ed25519 -N '' -f /data/sshd/host_key
/usr/sbin/sshd -p 2222 -h /data/sshd/host_key -o PidFile=/data/sshd/sshd.pid \
  -o AuthorizedKeysFile="$ssh_dir"/authorized_keys -o PasswordAuthentication=no -o UsePAM=no \
  -o StrictModes=no -E /data/sshd/log
if [ "${SWARMMAP_ROLE:-worker}" != head ]; then
  exec tail -f /dev/null  # a worker: mpirun on the head starts its rank over SSH
fi
# the head: wait until every worker's SSH server answers, then start the run
for host in $(awk '!/^#/ && NF {print $1}' /etc/swarmmap/cluster/hostfile); do
  [ "$host" = "$(hostname)" ] && continue
  until ssh -F "$ssh_dir"/config -o BatchMode=yes "$host" true 2>/dev/null; do sleep 1; done
done
token_file="${SWARMMAP_TOKEN_FILE:-/data/token}"
if [ ! -s "$token_file" ]; then
  umask 077
  head -c 32 /dev/urandom | base64 | tr '+/' '-_' | tr -d '=\n' > "$token_file"
  echo "swarmmap: made an API token in $token_file: $(cat "$token_file")"
fi
# Fixed port ranges for Open MPI's runtime (oob) and its messages (btl tcp), so that a firewall
# between real machines can let exactly these through (README: distributed evaluation).
exec mpirun --hostfile /etc/swarmmap/cluster/hostfile \
  --mca plm_rsh_args "-F $ssh_dir/config" \
  --mca btl tcp,self --mca oob_tcp_static_ipv4_ports 10000-10015 \
  --mca btl_tcp_port_min_v4 10100 --mca btl_tcp_port_range_v4 100 \
  /usr/local/bin/swarmmapd --evaluator mpi --bind 0.0.0.0 --port 8080 --data-dir /data \
  --web-root /usr/share/swarmmap/web --token-file "$token_file" "$@"
