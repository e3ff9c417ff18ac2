#!/usr/bin/env bash
# The scenario-file fuzz target under AFL++ on stable Rust (cargo-afl). Installs cargo-afl
# from crates.io and builds its AFL++ when they are missing, then fuzzes for SECONDS
# (default 60) from the seeds and fails if any input crashed the target.
# Usage, from anywhere: bash fuzz/afl.sh [SECONDS] [OUT_DIR]
# OUT_DIR (default fuzz/afl-out, ignored by git) keeps the queue: a later run with the same
# OUT_DIR resumes it. See fuzz/README.md for long and parallel runs.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-60}
out=${2:-afl-out}
cargo_afl_version=0.18.2

if ! cargo afl --version >/dev/null 2>&1; then
  cargo install cargo-afl --locked --version "$cargo_afl_version"
fi
# AFL++ itself, from the sources cargo-afl carries, once per Rust toolchain.
if ! log=$(cargo afl config --build 2>&1); then
  grep -q "already built" <<<"$log" || { echo "$log"; exit 1; }
fi
(cd afl && cargo afl build --release --locked --quiet)

seeds=$(mktemp -d)
trap 'rm -rf "$seeds"' EXIT
cp ../scenarios/*.toml seeds/scenario_file/* "$seeds"/
resume=()
if [ -d "$out/default/queue" ]; then resume=(-i -); else resume=(-i "$seeds"); fi
# No terminal UI, no CPU-governor or core-dump checks (containers and CI machines allow
# neither), no CPU pinning; -V stops after SECONDS, -t 10 s per input as in the libFuzzer run.
AFL_NO_UI=1 AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_AFFINITY=1 \
  cargo afl fuzz "${resume[@]}" -o "$out" -V "$seconds" -x scenario_file.dict -t 10000 \
  afl/target/release/scenario_file >"$out.log" 2>&1 || { tail -n 20 "$out.log"; exit 1; }

stats="$out/default/fuzzer_stats"
field() { awk -F' *: *' -v k="$1" '$1 == k { print $2 }' "$stats"; }
echo "afl: $(field execs_done) inputs in $(field run_time) s, $(field corpus_count) in the queue, $(field saved_crashes) crashes, $(field saved_hangs) hangs ($out)"
crashes=$(find "$out/default/crashes" -type f -name 'id:*' | wc -l)
if [ "$crashes" -gt 0 ]; then
  echo "afl: $crashes crashing inputs in $out/default/crashes; replay one with"
  echo "  fuzz/afl/target/release/scenario_file < FILE"
  exit 1
fi
