#!/usr/bin/env bash
# make bench: micro-benchmarks (Google Benchmark, human-readable) and the whole-scenario
# benchmarks, whose headline figures are printed as `bench: NAME VALUE UNIT` lines.
# Single-threaded by design (see README, "Performance").
set -euo pipefail
build=${1:-build}
"$build/bench/cellmatrix_micro_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
# The whole ch. 5 Nodal/FurinA run (BM_NodalRun360min): median of 5 repetitions, in ms.
nodal_ms=$("$build/bench/cellmatrix_micro_bench" --benchmark_filter='^BM_NodalRun360min$' \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=csv \
  2> /dev/null | awk -F, '$1 == "\"BM_NodalRun360min_median\"" { print $3 }')
printf 'bench: nodal360_ms %.4g ms\n' "$nodal_ms"
"$build/bench/cellmatrix_scenario_bench"
