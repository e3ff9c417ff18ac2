#!/usr/bin/env bash
# One shard of a Monte Carlo study as one task of a Slurm array job; deploy/slurm/submit.sh
# submits it (docs/cluster.md). rover reads its shard from the array itself:
# K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1 of N = SLURM_ARRAY_TASK_COUNT, so
# --array=0-3 and --array=1-4 both run shards 1..4 of 4. Each task writes
# OUT/<stem>/FRICTION/parts/part-K-of-N.json; merge.sbatch joins them.
#
# Environment (sbatch passes the submitter's): ROVER_BIN (default rover, from PATH),
# SCENARIO (default scenarios/serpentine-mc.toml), FRICTION (default slip), OUT (default out),
# relative to the submit folder. For a task submitted again on its own (submit.sh --resume),
# the array no longer tells its shard (an array of one task is shard 1 of 1), so
# FIXED_SHARDS=N and ARRAY_BASE name it: --shard K/N with K = SLURM_ARRAY_TASK_ID -
# ARRAY_BASE + 1. RESUME=1 adds --resume: the shard continues from what it had written.
#
# One CPU per task: rover runs a shard's samples on one core, and the array is the
# parallelism.
#SBATCH --job-name=rover-mc
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail

ROVER_BIN=${ROVER_BIN:-rover}
SCENARIO=${SCENARIO:-scenarios/serpentine-mc.toml}
FRICTION=${FRICTION:-slip}
OUT=${OUT:-out}
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array (deploy/slurm/submit.sh)}"

args=(run "$SCENARIO" --friction "$FRICTION" --out "$OUT" --quiet)
if [ -n "${FIXED_SHARDS:-}" ]; then
  args+=(--shard "$((SLURM_ARRAY_TASK_ID - ${ARRAY_BASE:-0} + 1))/$FIXED_SHARDS")
fi
[ "${RESUME:-0}" = 0 ] || args+=(--resume)

echo "rover-mc: array task $SLURM_ARRAY_TASK_ID (tasks ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}, $SLURM_ARRAY_TASK_COUNT in all) on $(hostname): $ROVER_BIN ${args[*]}" >&2
exec "$ROVER_BIN" "${args[@]}"
