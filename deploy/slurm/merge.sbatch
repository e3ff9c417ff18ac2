#!/usr/bin/env bash
# The merge after a Monte Carlo array job (deploy/slurm/mc.sbatch): joins the shards' parts
# into the result folder OUT/<stem>/FRICTION, which then holds the same files, byte for
# byte, as one unsharded `rover run` writes there. submit.sh submits it with
# --dependency=afterok:<array job>, so it starts only when every task succeeded.
#
# Environment: ROVER_BIN, SCENARIO, FRICTION, OUT as for mc.sbatch; SHARDS, when set, is
# the number of parts expected (a count that differs is reported; rover merge itself
# refuses missing or duplicate shards).
#
# Merging reads and writes files only: one CPU.
#SBATCH --job-name=rover-mc-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
shopt -s nullglob

ROVER_BIN=${ROVER_BIN:-rover}
SCENARIO=${SCENARIO:-scenarios/serpentine-mc.toml}
FRICTION=${FRICTION:-slip}
OUT=${OUT:-out}

dir=$OUT/$(basename "$SCENARIO" .toml)/$FRICTION
parts=("$dir"/parts/part-*.json)
if [ ${#parts[@]} -eq 0 ]; then
  echo "rover-mc-merge: no parts in $dir/parts (did the array job run?)" >&2
  exit 1
fi
if [ -n "${SHARDS:-}" ] && [ ${#parts[@]} -ne "$SHARDS" ]; then
  echo "rover-mc-merge: note: ${#parts[@]} files match $dir/parts/part-*.json, $SHARDS shards expected" >&2
fi
echo "rover-mc-merge: ${#parts[@]} parts into $dir on $(hostname)" >&2
exec "$ROVER_BIN" merge "$dir" "${parts[@]}"
