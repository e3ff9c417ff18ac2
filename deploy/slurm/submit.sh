#!/usr/bin/env bash
# Submits a sharded Monte Carlo study to Slurm: an array job of SHARDS tasks (mc.sbatch,
# one shard each) and a merge (merge.sbatch) that starts only when every task succeeded
# (--dependency=afterok on the array's job id). Prints both job ids, last as
# ARRAY_JOB_ID=... and MERGE_JOB_ID=... lines for scripts. docs/cluster.md has the walk-through.
#
# Usage: [VAR=value ...] deploy/slurm/submit.sh [--resume K[,K...]]
#   --resume K,...  submits shards K,... (1-based) again with rover's --resume, and a new
#                   merge after them: for tasks that failed or were cut off by a time limit.
#                   The first merge never starts then (squeue shows it pending for
#                   DependencyNeverSatisfied); scancel it.
#
# Environment, with defaults:
#   ROVER_BIN=rover  SCENARIO=scenarios/serpentine-mc.toml  FRICTION=slip  OUT=out
#   SHARDS=4         the number of shards = tasks in the array
#   ARRAY_BASE=0     the first array index (0 gives --array=0-3, 1 gives --array=1-4)
#   ARRAY_LIMIT      at most this many tasks at once (--array=0-999%ARRAY_LIMIT), unset: no limit
#   LOG_DIR=OUT/slurm-logs   the jobs' output: mc-<job>_<task>.out, merge-<job>.out
# Paths are made absolute here, since the jobs run on compute nodes that must see the same
# files (a shared file system) but not necessarily the same working folder. Partition,
# account and time limit come from sbatch's own variables (SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_TIMELIMIT) or the cluster's defaults.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
die() { echo "submit: error: $*" >&2; exit 1; }

resume=''
case ${1:-} in
  '') ;;
  --resume) resume=${2:?--resume needs shard numbers, e.g. --resume 3 or --resume 2,4} ;;
  *) die "usage: $0 [--resume K[,K...]]" ;;
esac

SCENARIO=$(realpath -m "${SCENARIO:-scenarios/serpentine-mc.toml}")
FRICTION=${FRICTION:-slip}
OUT=$(realpath -m "${OUT:-out}")
ROVER_BIN=${ROVER_BIN:-rover}
# A name with a slash is a path (made absolute); a bare name is looked up in the jobs' PATH.
[[ $ROVER_BIN != */* ]] || ROVER_BIN=$(realpath -m "$ROVER_BIN")
SHARDS=${SHARDS:-4}
ARRAY_BASE=${ARRAY_BASE:-0}
LOG_DIR=$(realpath -m "${LOG_DIR:-$OUT/slurm-logs}")
[[ $SHARDS =~ ^[1-9][0-9]*$ ]] || die "SHARDS=$SHARDS is not a whole number >= 1"
[[ $ARRAY_BASE =~ ^[0-9]+$ ]] || die "ARRAY_BASE=$ARRAY_BASE is not a whole number >= 0"
[ -f "$SCENARIO" ] || die "no scenario file $SCENARIO"
command -v sbatch >/dev/null || die "no sbatch here (on a local test cluster: eval \"\$(bash scripts/slurm-local.sh env)\")"
export ROVER_BIN SCENARIO FRICTION OUT SHARDS ARRAY_BASE
# Slurm does not create the folders of --output.
mkdir -p "$OUT" "$LOG_DIR"

last=$((ARRAY_BASE + SHARDS - 1))
if [ -z "$resume" ]; then
  array="$ARRAY_BASE-$last"
  # Each task's shard comes from the array's own variables (ID - MIN + 1 of COUNT).
  export RESUME=0 FIXED_SHARDS=
  what="shards 1-$SHARDS of $SHARDS as array tasks $array"
else
  indexes=()
  IFS=, read -ra ks <<<"$resume"
  for k in "${ks[@]}"; do
    [[ $k =~ ^[1-9][0-9]*$ ]] && [ "$k" -le "$SHARDS" ] || die "--resume $k: a shard is 1..$SHARDS"
    indexes+=($((ARRAY_BASE + k - 1)))
  done
  array=$(IFS=,; echo "${indexes[*]}")
  # A partial array cannot tell a task its shard (--array=2 alone is shard 1 of 1), so
  # mc.sbatch passes --shard K/SHARDS, K from the task's index and ARRAY_BASE.
  export RESUME=1 FIXED_SHARDS=$SHARDS
  what="shards $resume of $SHARDS again, with --resume, as array tasks $array"
fi
[ -z "${ARRAY_LIMIT:-}" ] || array+="%$ARRAY_LIMIT"

# --export=ALL: the jobs get the variables above even where the site sets SBATCH_EXPORT=NONE.
array_id=$(sbatch --parsable --export=ALL --array="$array" \
  --output="$LOG_DIR/mc-%A_%a.out" "$here/mc.sbatch")
array_id=${array_id%%;*}
merge_id=$(sbatch --parsable --export=ALL --dependency="afterok:$array_id" \
  --output="$LOG_DIR/merge-%j.out" "$here/merge.sbatch")
merge_id=${merge_id%%;*}

stem=$(basename "$SCENARIO" .toml)
echo "submit: array job $array_id: $what ($LOG_DIR/mc-${array_id}_<task>.out)"
echo "submit: merge job $merge_id after array $array_id succeeds: $OUT/$stem/$FRICTION ($LOG_DIR/merge-$merge_id.out)"
echo "ARRAY_JOB_ID=$array_id"
echo "MERGE_JOB_ID=$merge_id"
