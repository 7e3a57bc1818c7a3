#!/usr/bin/env bash
# One closed-loop scenario (tests/scenario/CMakeLists.txt):
#   scenario.sh loop|kill_simulator|kill_robot MISSION_SH BIN_DIR ROUTE OUT_DIR
# loop: the counter-clockwise loop around the house's kitchen island (100 s of sim time, about
#   4 minutes at the 2-core real-time factor 0.5): ends with route_done, no collision, tracking
#   never LOST, ATE RMSE under 5 cm, at least one loop closed (the
#   route returns to its start), every run-folder file present and well-formed, no motor_control
#   deadline miss. 30 s into it the simulator's camera and lidar pause for 1 s: the robot's drives
#   must be commanded to zero within 200 ms of the last frame or scan (SPEC section 8), and the
#   route go on when they return.
# kill_simulator / kill_robot: SIGKILL one program 10 s of sim time into the same route; the other
#   notices within a second (the robot stops its wheels; the simulator's drives stop by themselves)
#   and the run folder says what happened.
set -uo pipefail
what="$1" mission="$2" bin="$3" route="$4" out="$5"
here="$(cd "$(dirname "$0")" && pwd)"
data="${EXPLORB_DATA_DIR:-$here/../../../shared/data}"
if [[ ! -d "$data/worlds/small-house" ]]; then
  echo "SKIP: no AWS house at $data/worlds/small-house"
  exit 77
fi
rm -rf "$out"
case "$what" in loop) domain=181 ;; kill_simulator) domain=182 ;; kill_robot) domain=183 ;; esac
args=(house --route "$route" --pose 0 0 3.14159 --rtf 0.5 --out "$out" --bin "$bin" --no-watch
      --domain "$domain")  # CAN over UDP on ports mission.sh chooses free
py=/usr/bin/python3

if [[ "$what" == loop ]]; then
  bash "$mission" "${args[@]}" --pause-sensors 30 1
  rc=$?
  echo "mission.sh exit code $rc"
  exec "$py" "$here/check_run.py" "$out" loop "$rc" "$bin"
fi

# Kill one program once the robot has driven 10 s of sim time (two checkpoints of its run folder).
bash "$mission" "${args[@]}" &
mission_pid=$!
for _ in $(seq 1 1800); do
  grep -qE '^progress: sim ([1-9][0-9])\.' "$out/explorb.log" 2>/dev/null && break
  kill -0 "$mission_pid" 2>/dev/null || break
  sleep 0.1
done
if [[ "$what" == kill_simulator ]]; then
  victim=$(pgrep -f "explorb-sim run .*--run-dir $out") witness="$out/explorb.log" pattern='^run ended: simulator_lost'
else
  victim=$(pgrep -f "explorb --config $out/explorb.yaml") witness="$out/sim.log" pattern='^robot lost'
fi
if [[ -z "$victim" ]]; then
  echo "FAIL: the program to kill is not running (did the mission start?)"; tail -5 "$out"/*.log
  kill "$mission_pid" 2>/dev/null; wait "$mission_pid"; exit 1
fi
kill -KILL $victim
killed_at=$(date +%s.%N)
noticed_at=""
for _ in $(seq 1 100); do  # up to 5 s
  if grep -qE "$pattern" "$witness" 2>/dev/null; then noticed_at=$(date +%s.%N); break; fi
  sleep 0.05
done
wait "$mission_pid"
rc=$?
echo "mission.sh exit code $rc"
if [[ -z "$noticed_at" ]]; then echo "FAIL: nothing in $witness matched '$pattern' within 5 s of the kill"; exit 1; fi
exec "$py" "$here/check_run.py" "$out" "$what" "$rc" "$bin" "$killed_at" "$noticed_at"
