#!/usr/bin/env bash
# Submit an `ascent montecarlo` campaign to Slurm: an array job of MC_SHARDS shards
# (montecarlo.sbatch) and a merge job that starts once every shard has succeeded
# (merge.sbatch, --dependency=afterok). Prints the two job ids.
#
#   MC_RUNS=1000000 MC_SEED=1 MC_SHARDS=100 MC_OUT=/shared/mc ASCENT=/shared/bin/ascent \
#     examples/slurm/submit.sh
#
# Parameters (environment variables, passed on to the jobs):
#   ASCENT       the ascent binary, on a path every node sees   (default: ascent on PATH)
#   MC_RUNS      runs in the whole population                   (default: 10000)
#   MC_SEED      seed of the population                         (default: 1)
#   MC_SHARDS    number of shards (array tasks)                 (default: 4)
#   MC_SCENARIO  scenario TOML with a [dispersions] table       (default: the built-in seed-dispersed)
#   MC_OUT       campaign directory, on a shared filesystem     (default: mc); the merged
#                campaign is written to $MC_OUT/merged
#   MC_WAIT      1: wait for each job to end (sbatch --wait) and fail if it failed (default: 0)
# Further arguments are passed to both sbatch calls (e.g. --partition=batch --time=1:00:00).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"

export ASCENT=${ASCENT:-ascent}
export MC_RUNS=${MC_RUNS:-10000}
export MC_SEED=${MC_SEED:-1}
export MC_SHARDS=${MC_SHARDS:-4}
export MC_SCENARIO=${MC_SCENARIO:-}
export MC_OUT=${MC_OUT:-mc}

wait=()
if [[ "${MC_WAIT:-0}" == 1 ]]; then
  wait=(--wait)
fi

array_id=$(sbatch --parsable "${wait[@]}" --array="1-$MC_SHARDS" "$@" "$here/montecarlo.sbatch")
array_id=${array_id%%;*}
echo "shards: job $array_id (array 1-$MC_SHARDS) -> $MC_OUT/shard-K"
merge_id=$(sbatch --parsable "${wait[@]}" --dependency="afterok:$array_id" "$@" "$here/merge.sbatch")
merge_id=${merge_id%%;*}
echo "merge:  job $merge_id (after $array_id) -> $MC_OUT/merged"
