#!/usr/bin/env bash
# Runs two processes of a DDS test: A in the background, then (after DELAY s) B in the
# foreground. Passes when B exits 0 and A exits 0 (or is still running, then it is stopped).
#   run_pair.sh DELAY -- A... -- B...
set -u
delay="$1"; shift
[ "$1" = "--" ] || { echo "run_pair.sh: expected -- after DELAY" >&2; exit 2; }
shift
a=(); while [ $# -gt 0 ] && [ "$1" != "--" ]; do a+=("$1"); shift; done
shift
b=("$@")
"${a[@]}" & apid=$!
trap 'kill $apid 2>/dev/null' EXIT
sleep "$delay"
timeout 120 "${b[@]}"; brc=$?
if kill -0 $apid 2>/dev/null; then kill $apid; wait $apid 2>/dev/null; arc=0; else wait $apid; arc=$?; fi
echo "run_pair: A exit $arc, B exit $brc"
[ $arc -eq 0 ] && [ $brc -eq 0 ]
