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

echo "== release build (warnings as errors)"
cmake --preset release >/dev/null
cmake --build --preset release
if [ -n "$label" ]; then
  ctest --preset release -L "$label"
else
  ctest --preset release
fi

if [ "$sanitizers" = 1 ]; then
  for s in tsan asan; do
    echo "== unit tests under ${s}"
    cmake --preset "$s" >/dev/null
    cmake --build --preset "$s" --target explorb_unit_tests
    ctest --preset "$s"
  done
  echo "== fuzz harnesses on their corpora (regression)"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
  ctest --preset fuzz
fi
