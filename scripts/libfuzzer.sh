#!/usr/bin/env bash
# Runs the libFuzzer target (fuzz/scenario_fuzzer.cpp) for SECONDS (make libfuzzer; CI: 120 s).
#   scripts/libfuzzer.sh BUILD_DIR SECONDS [WORK_DIR]
# LIBFUZZER_SEED (environment) fixes libFuzzer's random seed (CI: 1, so that its two minutes
# walk the same inputs on every machine); unset or 0, libFuzzer draws one.
# The corpus grows in WORK_DIR/corpus (default runs/libfuzzer) from the seeds fuzz/corpus and
# every shipped scenario, with a dictionary of every key and section name the scenarios use.
# A crash, a leak, a timeout (20 s per input) or an out-of-memory (2 GiB) is kept as
# WORK_DIR/crashes/crash-* (or timeout-*, oom-*) and the script exits non-zero; once fixed,
# copy the input to fuzz/regressions/ (replayed by FuzzCorpus.FoundInputsStayFixed).
set -euo pipefail
build=${1:?build folder}
seconds=${2:?seconds}
work=${3:-runs/libfuzzer}
repo=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work/corpus" "$work/crashes"
cp "$repo"/fuzz/corpus/*.toml "$work/corpus/"
find "$repo/scenarios" -name '*.toml' | while read -r f; do
  cp "$f" "$work/corpus/$(basename "$(dirname "$f")")_$(basename "$f")"
done
# The dictionary: every key (`key =`), section header and quoted word (type names, choices,
# kind pairs) of the seeds.
seeds=("$repo"/fuzz/corpus/*.toml $(find "$repo/scenarios" -name '*.toml'))
{
  cat "${seeds[@]}" | grep -oE '^\s*(\[\[?[A-Za-z_.]+\]\]?|[A-Za-z_][A-Za-z0-9_]*\s*=)' | tr -d ' ='
  cat "${seeds[@]}" | grep -oE '"[A-Za-z0-9_:.]+"' | tr -d '"'
} | sort -u | sed 's/\\/\\\\/g; s/"/\\"/g; s/.*/"&"/' > "$work/scenario.dict"
# The run stops at the first finding (the input is kept; the exit status is non-zero).
exec "$build/fuzz/scenario_fuzzer" "$work/corpus" -dict="$work/scenario.dict" \
  -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=16384 \
  -artifact_prefix="$work/crashes/" -print_final_stats=1 -seed="${LIBFUZZER_SEED:-0}"
