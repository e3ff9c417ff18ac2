#!/usr/bin/env bash
# A smoke run of the scenario-file fuzz target (needs a nightly toolchain and cargo-fuzz:
# `cargo install cargo-fuzz`). Usage, from anywhere: bash fuzz/run.sh [SECONDS] [JOBS]
# Seeds: scenarios/*.toml and fuzz/seeds/scenario_file/; new inputs go to
# fuzz/corpus/scenario_file/, crashes to fuzz/artifacts/scenario_file/ (both ignored by git).
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-120}
jobs=${2:-1}
parallel=()
if [ "$jobs" -gt 1 ]; then parallel=(-jobs="$jobs" -workers="$jobs"); fi
mkdir -p corpus/scenario_file
exec cargo +nightly fuzz run scenario_file corpus/scenario_file ../scenarios seeds/scenario_file -- \
  -dict=scenario_file.dict -max_total_time="$seconds" -max_len=16384 -timeout=10 -print_final_stats=1 "${parallel[@]}"
