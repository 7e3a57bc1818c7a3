#!/usr/bin/env bash
# Benchmarks (not tests): builds the explorb-bench-* programs and runs each, medians of 3 runs.
#   toolchain/bench.sh [extra Google Benchmark arguments, e.g. --benchmark_filter=Spsc]
set -euo pipefail
cd "$(dirname "$0")/.."
toolchain/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
for b in build/bin/explorb-bench-*; do
  echo "== $b"
  "$b" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true "$@"
done
