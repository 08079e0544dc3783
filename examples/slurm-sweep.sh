#!/usr/bin/env bash
# A large `locus sweep` as a Slurm job array: each array task evaluates one shard on the cores
# Slurm gives it, and a dependent job merges the shards into the file one unsharded run writes.
#
#   mkdir -p shards
#   jobid=$(sbatch --parsable examples/slurm-sweep.sh)
#   sbatch --dependency=afterok:$jobid --wrap \
#     'locus merge shards/row6-*.csv --out row6-study.csv'
#
#SBATCH --job-name=locus-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=00:30:00
#SBATCH --output=shards/slurm-%A_%a.log
set -euo pipefail
N=${SLURM_ARRAY_TASK_COUNT:-16}
I=${SLURM_ARRAY_TASK_ID:?run under sbatch (or set SLURM_ARRAY_TASK_ID)}
locus sweep hess-row6 \
  --param T1=5:0.2:100 --param tau0=0.2:0.6:100 \
  --measure phase_margin_deg,crossover_rad_s,jw_crossing,inner_real_root \
  --jobs "${SLURM_CPUS_PER_TASK:-0}" --shard "$I/$N" \
  --out "shards/row6-$(printf '%04d' "$I").csv"
