#!/usr/bin/env bash
# explorb-sim run --can-udp when the robot goes away: a stub master sends SYNCs until the drives
# answer and 2 s more, then falls silent; the simulator must say "robot lost", exit 3 within a few
# seconds and leave a run folder whose sim.json says robot_lost (at a sim time, not null).
#   check_robot_lost.sh SIM STUB DOMAIN SIM_PORT MASTER_PORT DIR
set -u
sim="$1" stub="$2" domain="$3" simPort="$4" masterPort="$5" dir="$6"
rm -rf "$dir"
err="$dir.stderr"
mkdir -p "$(dirname "$dir")"
"$sim" run --world procedural --domain "$domain" --rtf 1 --duration 60 --can-udp "$simPort" "$masterPort" \
  --run-dir "$dir" 2>"$err" & simPid=$!
trap 'kill $simPid 2>/dev/null' EXIT
"$stub" --local "$masterPort" --remote "$simPort" --seconds 2 || { echo "the stub failed"; exit 1; }
stubEnd=$(date +%s%N)
wait $simPid; rc=$?
trap - EXIT
waitedMs=$(( ($(date +%s%N) - stubEnd) / 1000000 ))
cat "$err"
echo "explorb-sim exited $rc, ${waitedMs} ms after the master fell silent"
[ "$rc" -eq 3 ] || { echo "FAIL: expected exit 3"; exit 1; }
grep -q "robot lost: no CAN traffic from the master for 0.5 s at sim t=" "$err" || { echo "FAIL: no 'robot lost' message"; exit 1; }
[ "$waitedMs" -lt 5000 ] || { echo "FAIL: took over 5 s to notice"; exit 1; }
cat "$dir/sim.json" || { echo "FAIL: no sim.json"; exit 1; }
grep -q '"end_reason": "robot_lost"' "$dir/sim.json" || { echo "FAIL: end_reason"; exit 1; }
grep -qE '"robot_lost_at_s": [0-9]+\.[0-9]+' "$dir/sim.json" || { echo "FAIL: robot_lost_at_s"; exit 1; }
[ -f "$dir/ground_truth.tum" ] || { echo "FAIL: no ground_truth.tum"; exit 1; }
echo "ok"
