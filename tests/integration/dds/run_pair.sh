#!/usr/bin/env bash
# Runs two processes of a live test: A in the background, then B in the foreground once A is ready.
# Passes when B exits 0 and A exits 0 (or is still running, then it is stopped).
#   run_pair.sh -- A... -- B...
# An argument @READY@ in A's command is replaced by a fresh file name: A writes that file when it is
# ready (dds_probe --ready, explorb-sim run --ready), and B starts then (at most 120 s later; A
# exiting first fails the test). Without @READY@, B starts at once.
set -u
[ "${1:-}" = "--" ] || { echo "run_pair.sh: expected -- A... -- B..." >&2; exit 2; }
shift
ready=""
a=(); while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  if [ "$1" = "@READY@" ]; then ready="$(mktemp -u "${TMPDIR:-/tmp}/run_pair.XXXXXX.ready")"; a+=("$ready"); else a+=("$1"); fi
  shift
done
shift
b=("$@")
"${a[@]}" & apid=$!
trap 'kill $apid 2>/dev/null; [ -n "$ready" ] && rm -f "$ready"' EXIT
if [ -n "$ready" ]; then
  . "$(dirname "$0")/ready.sh"
  wait_ready "$ready" $apid 120 || { echo "run_pair: A was not ready"; exit 1; }
fi
timeout 120 "${b[@]}"; brc=$?
if kill -0 $apid 2>/dev/null; then kill $apid; wait $apid 2>/dev/null; arc=0; else wait $apid; arc=$?; fi
echo "run_pair: A exit $arc, B exit $brc"
[ $arc -eq 0 ] && [ $brc -eq 0 ]
