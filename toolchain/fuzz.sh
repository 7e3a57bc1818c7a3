#!/usr/bin/env bash
# Runs the libFuzzer harnesses of tests/fuzz long (issue 22): configures and builds the fuzz preset
# (clang, ASan+UBSan, build-fuzz/), runs each harness for SECONDS on a working corpus outside the
# source tree (build-fuzz/corpus/NAME: seeded from tests/fuzz/corpus/NAME, kept between runs, so a
# run goes on from what the last one found), and prints per harness the executions per second, the
# coverage (cov: edges, from libFuzzer's last status line) and the findings (crash-*, leak-*,
# timeout-*, oom-* in build-fuzz/findings/NAME; the log is build-fuzz/findings/NAME.log). A harness
# stops at its first finding. Exits 1 if any harness found something. ctest --preset fuzz is the
# short regression check of the same harnesses.
#
#   toolchain/fuzz.sh                 every harness, 600 s each
#   toolchain/fuzz.sh TARGET          one harness (a name of --list, e.g. dds_samples), 600 s
#   toolchain/fuzz.sh TARGET SECONDS  one harness, or every one with TARGET "all", for SECONDS
#   toolchain/fuzz.sh --list          the harness names
set -euo pipefail
cd "$(dirname "$0")/.."

harnesses() { sed -n 's/^explorb_fuzz_harness(\([a-z0-9_]*\) .*/\1/p' tests/fuzz/CMakeLists.txt; }

target="all"
seconds=600
case "${1:-}" in
  -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
  --list) harnesses; exit 0 ;;
  "") ;;
  *) target="$1" ;;
esac
if [ $# -ge 2 ]; then seconds="$2"; fi
[ $# -le 2 ] || { echo "fuzz.sh: too many arguments (see --help)" >&2; exit 2; }
[[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -gt 0 ] || { echo "fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2; }
if [ "$target" = all ]; then
  mapfile -t names < <(harnesses)
elif harnesses | grep -qx "$target"; then
  names=("$target")
else
  echo "fuzz.sh: no harness '$target' (toolchain/fuzz.sh --list names them)" >&2
  exit 2
fi

toolchain/install-deps.sh
echo "== fuzz build (clang, ASan+UBSan, libFuzzer)"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

build=build-fuzz
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp}"
report=()
found=0
for name in "${names[@]}"; do
  corpus="$build/corpus/$name" findings="$build/findings/$name" log="$build/findings/$name.log"
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$name"/* "$corpus"/ 2>/dev/null || true
  before="$(find "$findings" -type f | wc -l)"
  echo "== $name: ${seconds} s on $corpus ($(find "$corpus" -type f | wc -l) inputs)"
  rc=0
  "$build/bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1 || rc=$?
  status="$(grep -E '^#[0-9]+' "$log" | grep 'cov:' | tail -1 || true)"
  edges="$(sed -n 's/.* cov: \([0-9]*\) .*/\1/p' <<<"$status")"
  execs="$(sed -n 's/^stat::average_exec_per_sec: *\([0-9]*\)/\1/p' "$log")"
  new="$(( $(find "$findings" -type f | wc -l) - before ))"
  if [ "$rc" -ne 0 ] || [ "$new" -gt 0 ]; then
    found=1
    what="$(grep -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$log" || echo "exit $rc")"
    report+=("$(printf '%-16s %8s exec/s %6s edges  FINDING: %s (%s)' "$name" "${execs:-?}" "${edges:-?}" "$what" "$findings")")
  else
    report+=("$(printf '%-16s %8s exec/s %6s edges  no findings' "$name" "${execs:-?}" "${edges:-?}")")
  fi
  echo "${report[-1]}"
done

echo "== summary (${seconds} s each; logs in $build/findings/NAME.log)"
printf '%s\n' "${report[@]}"
exit "$found"
