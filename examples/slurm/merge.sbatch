#!/usr/bin/env bash
# The merge of an `ascent montecarlo` campaign's shards, run after the array job of
# examples/slurm/montecarlo.sbatch has succeeded:
#
#   sbatch --dependency=afterok:$ARRAY_JOB_ID examples/slurm/merge.sbatch
#
# Writes $MC_OUT/merged: the files the whole campaign flown on one machine writes, byte for
# byte. Parameters as in montecarlo.sbatch (ASCENT, MC_OUT).
#SBATCH --job-name=ascent-mc-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=ascent-mc-merge-%j.out
set -euo pipefail

ASCENT=${ASCENT:-ascent}
MC_OUT=${MC_OUT:-mc}

shopt -s nullglob
shards=("$MC_OUT"/shard-*)
if ((${#shards[@]} == 0)); then
  echo "merge.sbatch: no shard directories in $MC_OUT" >&2
  exit 1
fi
exec "$ASCENT" montecarlo merge "${shards[@]}" --out "$MC_OUT/merged"
