#!/usr/bin/env bash
# One shard of an `ascent montecarlo` campaign per task of a Slurm array job.
#
#   sbatch --array=1-8 examples/slurm/montecarlo.sbatch      # 8 shards
#   examples/slurm/submit.sh                                 # the shards and the merge after them
#
# Task K (1-based, $SLURM_ARRAY_TASK_ID) flies shard K/N of the population, N being the
# array's last index, into $MC_OUT/shard-K. The run numbers, and so every draw, are the same
# as in the whole campaign flown on one machine: `ascent montecarlo merge` of the N shard
# directories writes the one-machine campaign's files byte for byte (examples/slurm/merge.sbatch).
#
# Parameters (environment variables; sbatch passes the submitting shell's environment):
#   ASCENT       the ascent binary, on a path every node sees        (default: ascent on PATH)
#   MC_RUNS      runs in the whole population                        (default: 10000)
#   MC_SEED      seed of the population                              (default: 1)
#   MC_SHARDS    number of shards N                                  (default: the array's last index)
#   MC_SCENARIO  scenario TOML with a [dispersions] table            (default: the built-in seed-dispersed)
#   MC_OUT       campaign directory, on a shared filesystem          (default: mc)
# Each task flies on the CPUs Slurm gives it (--cpus-per-task, default 1).
#SBATCH --job-name=ascent-mc
#SBATCH --array=1-4
#SBATCH --cpus-per-task=1
#SBATCH --output=ascent-mc-%A_%a.out
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run this script as a Slurm array job (sbatch --array=1-N)}"
ASCENT=${ASCENT:-ascent}
MC_RUNS=${MC_RUNS:-10000}
MC_SEED=${MC_SEED:-1}
MC_SHARDS=${MC_SHARDS:-${SLURM_ARRAY_TASK_MAX:?no MC_SHARDS and no SLURM_ARRAY_TASK_MAX}}
MC_OUT=${MC_OUT:-mc}

scenario=()
if [[ -n "${MC_SCENARIO:-}" ]]; then
  scenario=(--scenario "$MC_SCENARIO")
fi

mkdir -p "$MC_OUT"
exec "$ASCENT" montecarlo --runs "$MC_RUNS" --seed "$MC_SEED" "${scenario[@]}" \
  --shard "$SLURM_ARRAY_TASK_ID/$MC_SHARDS" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$MC_OUT/shard-$SLURM_ARRAY_TASK_ID" --quiet
