#!/usr/bin/env bash
# One fuzz_* ctest (tests/fuzz/CMakeLists.txt): runs HARNESS for SECONDS on a fresh copy of CORPUS
# in WORK (the source tree is never written), first replaying every committed input (the
# regressions), and fails when libFuzzer reports a crash, leak, UB, timeout or out-of-memory; the
# input that did it is left in WORK/crash-*, leak-*, timeout-* or oom-*.
#   run_harness.sh HARNESS CORPUS WORK SECONDS
set -euo pipefail
[ $# -eq 4 ] || { sed -n '2,6p' "$0"; exit 2; }
harness="$1" corpus="$2" work="$3" seconds="$4"
[ -d "$corpus" ] || { echo "run_harness: no corpus folder $corpus" >&2; exit 2; }
rm -rf "$work"
mkdir -p "$work/corpus"
cp -R "$corpus/." "$work/corpus/"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$(dirname "$0")/lsan.supp}"
# -timeout: an input taking 10 s is a hang; -rss_limit_mb: a parser must not take GBs of memory.
"$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/corpus"
