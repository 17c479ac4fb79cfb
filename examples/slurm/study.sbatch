#!/bin/bash
# A Slurm job array running examples/seed_roads.toml in 32 shards: array task K runs the study's
# tasks with index = K (mod 32). Submit from the repository's root, then the merge job after it:
#
#   jobid=$(sbatch --parsable examples/slurm/study.sbatch)
#   sbatch --dependency=afterok:$jobid examples/slurm/merge.sbatch
#
# A failed or pre-empted array task can be re-run alone (sbatch --array=K ...): it replaces its
# own shard directory atomically. `--shard slurm` reads K and N from SLURM_ARRAY_TASK_ID,
# SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_STEP and SLURM_ARRAY_TASK_COUNT; keep the array evenly
# spaced (0-31, 1-32 or 0-62:2).
#SBATCH --job-name=vbi-study
#SBATCH --array=0-31
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=out/roads/slurm-%A_%a.log
set -euo pipefail
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"   # vbi's threads: the cores Slurm gave
mkdir -p out/roads
vbi study examples/seed_roads.toml --shard slurm --out "out/roads/shard-${SLURM_ARRAY_TASK_ID}"
