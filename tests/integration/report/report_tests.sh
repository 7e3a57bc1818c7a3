#!/usr/bin/env bash
# explorb-report on a synthetic run folder. Usage: report_tests.sh REPORT_BINARY SCRATCH TEST
#   synthetic:           a straight 4.9 m run, the estimate 0.03 m to the side of the ground truth, a
#                        3-vertex / 2-edge pose graph and every summary: exit 0, metrics.json (ATE,
#                        unaligned RMSE 0.03 m, copied fields, budget misses) and map.png
#   missing_trajectory:  no trajectory.tum (the robot was killed): exit 1 naming it; the report is
#                        still written, "trajectory.tum": "missing", no ATE
#   malformed_line:      a 7-field line in trajectory.tum: exit 1 naming the file and line 3; the
#                        report says "malformed"
#   malformed_optional:  a wrong field in robot.json, no sim.json: the report is written (robot.json
#                        "malformed", sim.json "missing") and the exit code is 1
#   empty_trajectory:    a trajectory.tum of comments only (the robot never tracked) is well formed:
#                        exit 0, no ATE, "trajectory.tum": "ok"
#   no_folder:           RUN_DIR is not a folder: exit 1, nothing written
#   usage:               bad command lines exit 2
set -u
report="$1"; scratch="$2"; test="$3"
fail() { echo "FAIL: $*"; exit 1; }
dir="$scratch/$test"
rm -rf "$dir"; mkdir -p "$dir"

# The run folder: 50 poses at 10 Hz along x; the estimate at y = 0.03 (the map frame is the world).
make_run() {
  : > "$1/ground_truth.tum"; printf '# t x y z qx qy qz qw\n' > "$1/trajectory.tum"
  for i in $(seq 0 49); do
    printf '%d.%d %d.%d 0 0 0 0 0 1\n' $((i / 10)) $((i % 10)) $((i / 10)) $((i % 10)) >> "$1/ground_truth.tum"
    printf '%d.%d %d.%d 0.03 0 0 0 0 1\n' $((i / 10)) $((i % 10)) $((i / 10)) $((i % 10)) >> "$1/trajectory.tum"
  done
  local unit="1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1" strong="100 0 0 0 0 0 100 0 0 0 0 100 0 0 0 100 0 0 100 0 100"
  cat > "$1/pose_graph.g2o" <<G2O
# three keyframes (camera poses in map), a weak and a strong edge
VERTEX_SE3:QUAT 0 0.2 0.03 0.21 0 0 0 1
VERTEX_SE3:QUAT 1 2.2 0.03 0.21 0 0 0 1
VERTEX_SE3:QUAT 2 4.2 0.03 0.21 0 0 0 1
EDGE_SE3:QUAT 0 1 2 0 0 0 0 0 1 $unit
EDGE_SE3:QUAT 1 2 2 0 0 0 0 0 1 $strong
G2O
  cat > "$1/robot.json" <<'JSON'
{"end_reason": "duration", "keyframes": 3, "map_points": 1200, "loop_closures": 0, "relocalisations": 0,
 "frames": 150, "frames_lost": 0, "frames_dropped": 2, "waypoints_reached": 1, "waypoints_skipped": 0,
 "distance_m": 4.9, "sim_time_s": 5.0, "wall_time_s": 5.3, "tracking_lost_ever": false,
 "not_copied": {"nested": [1, 2, "three"]}}
JSON
  cat > "$1/timing.json" <<'JSON'
{"tasks": [
  {"name": "motor_control", "runs": 500, "budget_ms": 1, "p50_ms": 0.1, "p99_ms": 0.3, "max_ms": 1.5, "overruns": 2, "skipped": 1},
  {"name": "tracking", "runs": 150, "budget_ms": 33, "p50_ms": 12, "p99_ms": 30, "max_ms": 40, "overruns": 0, "skipped": 0}
]}
JSON
  cat > "$1/sim.json" <<'JSON'
{"collisions": 1, "sim_time_s": 5.0, "wall_time_s": 5.2, "rtf": 0.96, "end_reason": "duration", "distance_m": 4.9}
JSON
}

no_part() { ! ls "$1"/*.part >/dev/null 2>&1 || fail "a .part file was left behind: $(ls "$1"/*.part)"; }
is_png() { head -c 8 "$1" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || fail "$1 is not a PNG"; }

case "$test" in
  synthetic)
    make_run "$dir"
    "$report" "$dir" --world procedural > "$dir.out" 2>&1; rc=$?
    cat "$dir.out"
    [ $rc -eq 0 ] || fail "exit $rc, expected 0"
    no_part "$dir"
    is_png "$dir/map.png"
    python3 - "$dir/metrics.json" <<'PY' || fail "metrics.json is not as expected"
import json, sys
m = json.load(open(sys.argv[1]))
def check(ok, what):
    if not ok:
        sys.exit("metrics.json: " + what)
check(abs(m["ate_unaligned_rmse_m"] - 0.03) < 1e-6, "ate_unaligned_rmse_m %r, expected 0.03" % m["ate_unaligned_rmse_m"])
ate = m["ate"]
check(ate["pairs"] == 50 and ate["aligned"] == "se3", "ate pairs/aligned %r" % ate)
check(ate["rmse_m"] < 1e-6, "a constant offset of a straight run is aligned away: rmse %r" % ate["rmse_m"])
for k in ("mean_m", "median_m", "max_m"):
    check(k in ate, "ate." + k + " missing")
check(m["files"] == {"trajectory.tum": "ok", "ground_truth.tum": "ok", "pose_graph.g2o": "ok",
                     "robot.json": "ok", "timing.json": "ok", "sim.json": "ok"}, "files %r" % m["files"])
check(m["pose_graph"]["vertices"] == 3 and m["pose_graph"]["edges"] == 2, "pose_graph %r" % m["pose_graph"])
check(abs(m["pose_graph"]["max_weight"] / m["pose_graph"]["min_weight"] - 100) < 1e-6, "edge weights %r" % m["pose_graph"])
r = m["robot"]
check(r["end_reason"] == "duration" and r["keyframes"] == 3 and r["tracking_lost_ever"] is False, "robot %r" % r)
check(r["frames_dropped"] == 2 and r["distance_m"] == 4.9 and "not_copied" not in r, "robot %r" % r)
check(m["collisions"] == 1 and m["sim"]["rtf"] == 0.96, "collisions/sim %r %r" % (m["collisions"], m["sim"]))
check(m["budget_misses"] == {"motor_control": 3, "tracking": 0}, "budget_misses %r" % m["budget_misses"])
check(len(m["timing"]) == 2 and m["timing"][0]["p99_ms"] == 0.3, "timing %r" % m["timing"])
PY
    python3 -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); w,h=struct.unpack(">II",d[16:24]); sys.exit(0 if w>=800 else "map.png is %dx%d, expected >= 800 px wide" % (w,h))' "$dir/map.png" \
      || fail "map.png too small"
    ;;
  missing_trajectory)
    make_run "$dir"; rm "$dir/trajectory.tum"
    "$report" "$dir" --world procedural > "$dir.out" 2>&1; rc=$?
    cat "$dir.out"
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "trajectory.tum: missing" "$dir.out" || fail "the message does not name trajectory.tum"
    python3 - "$dir/metrics.json" <<'PY' || fail "metrics.json does not report the missing trajectory"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["files"]["trajectory.tum"] == "missing" and m["files"]["ground_truth.tum"] == "ok", m["files"]
assert m["ate"] is None and m["ate_unaligned_rmse_m"] is None and "trajectory.tum" in m["ate_error"], m
assert m["robot"]["keyframes"] == 3 and m["collisions"] == 1, m
PY
    is_png "$dir/map.png"
    no_part "$dir"
    ;;
  malformed_line)
    make_run "$dir"; sed -i '3s/.*/0.1 0.1 0.03 0 0 0 1/' "$dir/trajectory.tum"
    "$report" "$dir" --world procedural > "$dir.out" 2>&1; rc=$?
    cat "$dir.out"
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "trajectory.tum:3: expected \"timestamp tx ty tz qx qy qz qw\"" "$dir.out" || fail "the message does not name the file and line 3"
    python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); sys.exit(0 if m["files"]["trajectory.tum"] == "malformed" and m["ate"] is None and ":3:" in m["file_errors"]["trajectory.tum"] else m)' \
      "$dir/metrics.json" || fail "metrics.json does not report the malformed trajectory"
    no_part "$dir"
    ;;
  malformed_optional)
    make_run "$dir"; rm "$dir/sim.json"
    printf '{\n  "keyframes": 3,\n  "frames": "many"\n}\n' > "$dir/robot.json"
    "$report" "$dir" --world procedural > "$dir.out" 2>&1; rc=$?
    cat "$dir.out"
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "robot.json:3: frames: expected a non-negative integer" "$dir.out" || fail "the message does not name robot.json line 3"
    python3 - "$dir/metrics.json" <<'PY' || fail "metrics.json does not report the files"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["files"]["robot.json"] == "malformed" and m["files"]["sim.json"] == "missing", m["files"]
assert "robot.json:3:" in m["file_errors"]["robot.json"], m["file_errors"]
assert m["robot"] is None and m["sim"] is None and m["collisions"] is None, m
assert abs(m["ate_unaligned_rmse_m"] - 0.03) < 1e-6
PY
    is_png "$dir/map.png"
    no_part "$dir"
    ;;
  empty_trajectory)
    make_run "$dir"; printf '# timestamp tx ty tz qx qy qz qw (base_link in map)\n' > "$dir/trajectory.tum"
    "$report" "$dir" --world procedural > "$dir.out" 2>&1; rc=$?
    cat "$dir.out"
    [ $rc -eq 0 ] || fail "exit $rc, expected 0"
    python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); sys.exit(0 if m["files"]["trajectory.tum"] == "ok" and m["ate"] is None and m["poses"]["estimate"] == 0 and "no poses" in m["ate_error"] else m)' \
      "$dir/metrics.json" || fail "metrics.json does not report the empty trajectory"
    is_png "$dir/map.png"
    no_part "$dir"
    ;;
  no_folder)
    "$report" "$dir/none" --world procedural > "$dir.out" 2>&1; rc=$?
    cat "$dir.out"
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "$dir/none: not a folder" "$dir.out" || fail "the message does not name the folder"
    [ -z "$(ls -A "$dir")" ] || fail "something was written: $(ls -A "$dir")"
    ;;
  usage)
    "$report" > "$dir.out" 2>&1; [ $? -eq 2 ] || fail "no RUN_DIR must exit 2"
    grep -q "no RUN_DIR given" "$dir.out" || fail "no message for a missing RUN_DIR"
    "$report" "$dir" --bogus > "$dir.out" 2>&1; [ $? -eq 2 ] || fail "an unknown option must exit 2"
    grep -q "unknown option '--bogus'" "$dir.out" || fail "the unknown option is not named"
    "$report" "$dir" --seed minus1 > "$dir.out" 2>&1; [ $? -eq 2 ] || fail "a bad seed must exit 2"
    "$report" "$dir" --world > "$dir.out" 2>&1; [ $? -eq 2 ] || fail "--world without a value must exit 2"
    "$report" --help | grep -q "^usage: explorb-report RUN_DIR" || fail "--help"
    ;;
  *) echo "unknown test $test"; exit 2 ;;
esac
echo "PASS: $test"
