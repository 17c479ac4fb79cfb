#!/bin/bash
# The merge job of examples/slurm/study.sbatch: checks that the 32 shards are of one study and
# hold every task once (naming any missing shard), then writes out/roads-merged/results.csv,
# statistics.json and the DAF percentile figures.
#SBATCH --job-name=vbi-study-merge
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:15:00
#SBATCH --output=out/roads/slurm-merge-%j.log
set -euo pipefail
vbi study merge out/roads/shard-* --out out/roads-merged --force
