#!/usr/bin/env bash
# CI test of sharded Monte Carlo on a real Slurm: the 200-sample study run by one process,
# and again as a 4-task array job plus a dependent merge submitted by deploy/slurm/submit.sh
# to a single-node Slurm on this machine (scripts/slurm-local.sh); the two result folders
# must be equal byte for byte (the parts/ folder of the sharded run aside).
#
# Usage: [ROVER_BIN=target/release/rover] [SCENARIO=scenarios/serpentine-mc.toml]
#        [SLURM_MC_TIMEOUT=600] bash scripts/slurm-mc-test.sh      (as root; from anywhere)
# The local Slurm is started when it is not running, and then stopped again at the end,
# also on failure; one that was already running is used and left running. Output is kept
# in a folder under /tmp only on failure.
set -euo pipefail
cd "$(dirname "$0")/.."

ROVER_BIN=$(realpath -m "${ROVER_BIN:-target/release/rover}")
SCENARIO=$(realpath -m "${SCENARIO:-scenarios/serpentine-mc.toml}")
limit=${SLURM_MC_TIMEOUT:-600}
friction=slip
shards=4
stem=$(basename "$SCENARIO" .toml)

say() { echo "slurm-mc-test: $*"; }
fail() { echo "slurm-mc-test: FAILED: $*" >&2; exit 1; }

[ -x "$ROVER_BIN" ] || fail "no rover binary at $ROVER_BIN (set ROVER_BIN; cargo build --release --bin rover)"
[ -f "$SCENARIO" ] || fail "no scenario file $SCENARIO"

work=$(mktemp -d /tmp/slurm-mc-test.XXXXXX)
started='' array_id='' merge_id=''
cleanup() {
  local rc=$?
  if [ -n "$array_id$merge_id" ]; then
    scancel ${array_id:+"$array_id"} ${merge_id:+"$merge_id"} 2>/dev/null || true
  fi
  if [ -n "$started" ]; then
    bash scripts/slurm-local.sh stop || { echo "slurm-mc-test: FAILED: could not stop the local Slurm" >&2; rc=1; }
  fi
  if [ "$rc" = 0 ]; then
    rm -rf "$work"
  else
    echo "slurm-mc-test: FAILED; its files are kept in $work" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
# Any other command that fails says so (set -e alone would end the test silently).
trap 'echo "slurm-mc-test: FAILED: line $LINENO: $BASH_COMMAND" >&2' ERR
trap 'exit 130' INT TERM

# The job output files, and what Slurm says of each job: the evidence for any failure.
show_jobs() {
  local f
  for f in "$work"/slurm/slurm-logs/*.out; do
    [ -e "$f" ] || continue
    echo "---- $f" >&2
    tail -n 20 "$f" >&2
  done
  for f in $array_id $merge_id; do
    echo "---- scontrol show job $f" >&2
    scontrol show job "$f" -o 2>&1 | awk '{ line = ""
      for (i = 1; i <= NF; i++) if ($i ~ /^(JobId|ArrayTaskId|JobName|JobState|Reason|Dependency|ExitCode)=/) line = line " " $i
      print line }' >&2 || true
  done
}
job_fail() {
  show_jobs
  fail "$*"
}

if bash scripts/slurm-local.sh status >/dev/null 2>&1; then
  say "using the local Slurm that is already running (it is left running)"
else
  started=1
fi
bash scripts/slurm-local.sh start
eval "$(bash scripts/slurm-local.sh env)"

say "one process: $ROVER_BIN run $SCENARIO --friction $friction"
t0=$SECONDS
# Not as a shard, even if this test itself runs inside a Slurm array or an Indexed Job.
env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_COUNT -u SLURM_ARRAY_TASK_MIN -u JOB_COMPLETION_INDEX \
  timeout "$limit" "$ROVER_BIN" run "$SCENARIO" --friction "$friction" --out "$work/single" --quiet ||
  fail "the single-process run failed (exit $?)"
t_single=$((SECONDS - t0))

t0=$SECONDS
submitted=$(ROVER_BIN="$ROVER_BIN" SCENARIO="$SCENARIO" FRICTION="$friction" OUT="$work/slurm" \
  SHARDS=$shards ARRAY_BASE=0 bash deploy/slurm/submit.sh) || fail "submit.sh failed"
echo "$submitted"
array_id=$(sed -n 's/^ARRAY_JOB_ID=//p' <<<"$submitted")
merge_id=$(sed -n 's/^MERGE_JOB_ID=//p' <<<"$submitted")
[[ $array_id =~ ^[0-9]+$ && $merge_id =~ ^[0-9]+$ ]] || fail "no job ids in submit.sh's output"

# No accounting database here, so the jobs' states come from the controller, which keeps
# finished jobs for MinJobAge (10 minutes in slurm-local.sh's configuration).
states() { scontrol show job "$1" -o 2>/dev/null | grep -oE 'JobState=[A-Z_]+' | cut -d= -f2 | sort | uniq -c | awk '{ s = s (NR > 1 ? ", " : "") $1 " " $2 } END { print s }'; }
failed_states='FAILED|CANCELLED|TIMEOUT|NODE_FAIL|PREEMPTED|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE'
deadline=$((SECONDS + limit))
last=''
while :; do
  array_states=$(states "$array_id")
  merge_line=$(scontrol show job "$merge_id" -o 2>/dev/null) || job_fail "the controller no longer knows merge job $merge_id"
  merge_state=$(grep -oE 'JobState=[A-Z_]+' <<<"$merge_line" | cut -d= -f2)
  now="array: $array_states; merge: $merge_state; in queue: $(squeue -h -j "$array_id,$merge_id" 2>/dev/null | wc -l)"
  [ "$now" = "$last" ] || say "$now"
  last=$now
  [[ $array_states =~ $failed_states ]] && job_fail "a task of array job $array_id ended $array_states"
  [[ $merge_line == *Reason=DependencyNeverSatisfied* ]] && job_fail "merge job $merge_id can never start: a task failed"
  [ "$merge_state" = COMPLETED ] && break
  [[ $merge_state =~ ^($failed_states)$ ]] && job_fail "merge job $merge_id ended $merge_state"
  [ "$SECONDS" -lt "$deadline" ] || job_fail "timed out after $limit s (the jobs are cancelled)"
  sleep 2
done
t_slurm=$((SECONDS - t0))

# Every task and the merge completed with exit code 0.
tasks=$(scontrol show job "$array_id" -o | grep -c 'JobState=COMPLETED .*ExitCode=0:0' || true)
[ "$tasks" = "$shards" ] || job_fail "$tasks of $shards array tasks completed with exit code 0"
[[ $merge_line =~ ExitCode=0:0 ]] || job_fail "merge job $merge_id: $(grep -oE 'ExitCode=[0-9:]+' <<<"$merge_line")"

single=$work/single/$stem/$friction
merged=$work/slurm/$stem/$friction
parts=$(find "$merged/parts" -maxdepth 1 -name 'part-*.json' 2>/dev/null | wc -l)
[ "$parts" = "$shards" ] || job_fail "$parts files $merged/parts/part-*.json, $shards expected"
for f in samples.csv aggregate.json report.html; do
  [ -s "$single/$f" ] || fail "the single-process run wrote no $single/$f"
done
[ -d "$single/figures" ] || fail "the single-process run wrote no $single/figures/"
if ! diff -r --exclude=parts "$single" "$merged" >"$work/diff.txt" 2>&1; then
  head -n 40 "$work/diff.txt" >&2
  fail "the merged result $merged differs from the single-process result $single"
fi
files=$(find "$single" -type f | wc -l)
say "passed: the merge of $shards array tasks equals one process byte for byte ($files files);" \
  "one process $t_single s, array job and merge $t_slurm s"
