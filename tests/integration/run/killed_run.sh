#!/usr/bin/env bash
# A killed explorb keeps its run folder up to the last checkpoint (SPEC section 8; issue 22, item 11):
# explorb runs on its defaults (no simulator: no drives, no camera) with a run folder; once the
# first checkpoint is there it is killed with SIGKILL, and robot.json and timing.json must be
# complete JSON, robot.json marked a checkpoint, and no NAME.part left beside them.
#   killed_run.sh EXPLORB SCRATCH
set -u
explorb="$1"; scratch="$2"
dir="$scratch/killed_run"; rm -rf "$dir"; mkdir -p "$scratch"
fail() { echo "FAIL: $*"; exit 1; }
printf 'run:\n  duration_s: 60\n  output_dir: %s\ndds:\n  domain_id: 187\n' "$dir" > "$scratch/killed_run.yaml"
"$explorb" --config "$scratch/killed_run.yaml" > "$scratch/killed_run.log" 2>&1 &
pid=$!
for _ in $(seq 1 150); do  # the first checkpoint comes 5 s into the run
  [ -f "$dir/robot.json" ] && [ -f "$dir/timing.json" ] && break
  kill -0 "$pid" 2>/dev/null || { tail -5 "$scratch/killed_run.log"; fail "explorb ended before its first checkpoint"; }
  sleep 0.1
done
kill -KILL "$pid"; wait "$pid" 2>/dev/null
[ -f "$dir/robot.json" ] || fail "no robot.json 15 s into the run"
python3 - "$dir" <<'PY' || exit 1
import json, os, sys
d = sys.argv[1]
robot = json.load(open(os.path.join(d, "robot.json")))
timing = json.load(open(os.path.join(d, "timing.json")))
assert robot.get("checkpoint") is True and robot.get("end_reason") == "running", robot
assert robot.get("wall_time_s", 0) >= 4, robot
names = {t["name"] for t in timing["tasks"]}
assert "motor_control" in names and "tracking" in names, names
left = [f for f in os.listdir(d) if f.endswith(".part")]
assert not left, left
print(f"PASS: robot.json after {robot['wall_time_s']:.1f} s and timing.json of {len(names)} tasks survived SIGKILL")
PY
