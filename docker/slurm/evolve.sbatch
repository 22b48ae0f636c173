#!/bin/bash
# A Slurm batch job: `swarmmap evolve` of one job file across several nodes, bit-identical to a
# run on one machine. Rank 0 (the first task) coordinates and writes the outputs; every other
# task is a worker that evaluates on the CPUs Slurm gives it. Submit from a shared directory
# with the built repository:
#   sbatch docker/slurm/evolve.sbatch configs/jobs/explore.json runs/explore-seed7 --seed 7
# Without PMIx support in Slurm, replace the srun line by the mpirun one below it.
#SBATCH --job-name=swarmmap-evolve
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --output=swarmmap-evolve-%j.log
set -euo pipefail
job="${1:?usage: sbatch evolve.sbatch JOB.json OUT_DIR [swarmmap evolve flags]}"
out="${2:?usage: sbatch evolve.sbatch JOB.json OUT_DIR [swarmmap evolve flags]}"
shift 2
# One task more than the workers would be tidier (rank 0 mostly waits); with one task per node,
# rank 0 shares the first node with that node's worker threads: its own CPU is small (README).
srun --mpi=pmix --cpu-bind=none build/swarmmap evolve "$job" --out "$out" \
  --evaluator mpi --threads "$SLURM_CPUS_PER_TASK" "$@"
# mpirun --bind-to none --map-by ppr:1:node build/swarmmap evolve "$job" --out "$out" \
#   --evaluator mpi --threads "$SLURM_CPUS_PER_TASK" "$@"
