#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds with warnings as errors, runs
# every default test (every label but benchmark and long: unit, structure, integration, timing, hil,
# scenario), then builds the unit tests with ThreadSanitizer and with AddressSanitizer+
# UndefinedBehaviorSanitizer and runs them, then the fuzz harnesses (clang, libFuzzer) for a few
# seconds each on their seed corpora (a regression check; toolchain/fuzz.sh runs them long).
#
#   toolchain/test.sh                 everything above
#   toolchain/test.sh --no-sanitizers only the release build's tests (no sanitizers, no fuzzing)
#   toolchain/test.sh -L LABEL        only the release build's tests with that ctest label
set -euo pipefail
cd "$(dirname "$0")/.."

sanitizers=1
label=""
while [ $# -gt 0 ]; do
  case "$1" in
    --no-sanitizers) sanitizers=0 ;;
    -L) label="$2"; sanitizers=0; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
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

echo "== release build (warnings as errors)"
cmake --preset release >/dev/null
cmake --build --preset release
if [ -n "$label" ]; then
  run_ctest --preset release -L "$label"
else
  run_ctest --preset release
fi

if [ "$sanitizers" = 1 ]; then
  for s in tsan asan; do
    echo "== unit tests under ${s}"
    cmake --preset "$s" >/dev/null
    cmake --build --preset "$s" --target explorb_unit_tests
    run_ctest --preset "$s"
  done
  echo "== fuzz harnesses on their corpora (regression)"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
  run_ctest --preset fuzz
fi
