#!/usr/bin/env bash
# make bench: micro-benchmarks (Google Benchmark, human-readable) and the whole-scenario
# benchmarks, whose headline figures are printed as `bench: NAME VALUE UNIT` lines.
# Single-threaded by design (see README, "Performance").
set -euo pipefail
build=${1:-build}
"$build/bench/cellmatrix_micro_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
"$build/bench/cellmatrix_scenario_bench"
