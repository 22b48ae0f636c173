#!/bin/bash
# A Slurm batch job: swarmmapd for the length of the allocation, its jobs evaluated on every
# node. Rank 0 serves the API on the first node (its host name is printed); the data directory
# must be on that node or a shared file system. A job that is running when the allocation ends
# resumes from its last generation when this script is submitted again on the same --data-dir.
#   sbatch docker/slurm/swarmmapd.sbatch /shared/swarmmap-data
#SBATCH --job-name=swarmmapd
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=swarmmapd-%j.log
set -euo pipefail
data="${1:?usage: sbatch swarmmapd.sbatch DATA_DIR [swarmmapd flags]}"
shift
echo "swarmmapd: rank 0 on $(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)"
# --bind 0.0.0.0 needs a token: make one readable by you only, e.g.
#   (umask 077; head -c 32 /dev/urandom | base64 > ~/.swarmmap-token)
srun --mpi=pmix --cpu-bind=none build/swarmmapd --evaluator mpi --data-dir "$data" \
  --bind 0.0.0.0 --port 8080 --token-file "$HOME/.swarmmap-token" --dds off \
  --workers "$SLURM_CPUS_PER_TASK" "$@"
