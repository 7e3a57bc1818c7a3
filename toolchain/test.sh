#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, then
#   1. the release build (GCC, warnings as errors) and its tests but the unit tests: structure,
#      integration, timing, hil, scenario (ctest preset `system`, two at a time; live ones alone);
#   2. the asan build (clang, AddressSanitizer + UndefinedBehaviorSanitizer): every unit test, and
#      each fuzz harness (libFuzzer) a few seconds on its seed corpus (a regression check;
#      toolchain/fuzz.sh runs them long);
#   3. the tsan build (clang, ThreadSanitizer): the unit tests that run threads (label "threads").
# Each stage ends with its ten slowest tests, the run with each stage's time.
#
#   toolchain/test.sh                 everything above (CI)
#   toolchain/test.sh --all           also the unit tests in the release build, the benchmarks'
#                                     smoke runs (label benchmark) and the long tests (label long)
#   toolchain/test.sh --no-sanitizers only the release build, with its unit tests
#   toolchain/test.sh -L LABEL        only the release build's tests with that ctest label
set -euo pipefail
cd "$(dirname "$0")/.."

sanitizers=1 all=0
label=""
while [ $# -gt 0 ]; do
  case "$1" in
    --all) all=1 ;;
    --no-sanitizers) sanitizers=0 ;;
    -L) label="${2:?-L needs a label}"; sanitizers=0; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "test.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

toolchain/install-deps.sh

# ctest with these arguments, then the ten slowest of its tests (where the time goes). ctest's exit code.
run_ctest() {
  local log rc=0
  log=$(mktemp)
  ctest "$@" 2>&1 | tee "$log" || rc=1
  echo "-- the ten slowest:"
  sed -nE 's/.*Test +#[0-9]+: ([^ ]+) .* ([0-9.]+) sec$/\2 s  \1/p' "$log" | sort -rn | head -10
  rm -f "$log"
  return "$rc"
}

stages=()
stage_done() { stages+=("$(printf '%-44s %4d s' "$1" $((SECONDS - stage_start)))"); }

stage_start=$SECONDS
echo "== release build (warnings as errors)"
cmake --preset release >/dev/null
if [ -n "$label" ] || [ "$sanitizers" = 0 ] || [ "$all" = 1 ]; then
  cmake --build --preset release  # with the unit tests
else
  cmake --build build --target all
fi
if [ -n "$label" ]; then
  run_ctest --preset release -L "$label"
elif [ "$sanitizers" = 0 ] || [ "$all" = 1 ]; then
  run_ctest --preset release
else
  run_ctest --preset system
fi
stage_done "release build and tests"
if [ "$all" = 1 ]; then
  stage_start=$SECONDS
  echo "== benchmarks' smoke runs and the long tests"
  run_ctest --test-dir build -L 'benchmark|long'
  stage_done "benchmarks' smoke runs and the long tests"
fi

if [ "$sanitizers" = 1 ]; then
  for s in asan tsan; do
    stage_start=$SECONDS
    echo "== ${s} build and tests"
    cmake --preset "$s" >/dev/null
    cmake --build --preset "$s"
    run_ctest --preset "$s"
    stage_done "${s} build and tests"
  done
fi
echo "== time per stage"
printf '%s\n' "${stages[@]}"
printf '%-44s %4d s\n' "the whole run" "$SECONDS"
