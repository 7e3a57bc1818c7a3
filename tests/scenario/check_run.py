"""Checks one scenario's run folder (tests/scenario/scenario.sh): every assertion names the file and
the value it found. Usage: check_run.py RUN_DIR loop|kill_simulator|kill_robot MISSION_RC BIN_DIR [KILLED_AT NOTICED_AT]"""
import json
import math
import os
import subprocess
import sys

run, what, rc, bin_dir = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
failures = []


def check(ok, text):
    print(("ok   " if ok else "FAIL ") + text)
    if not ok:
        failures.append(text)


def path(name):
    return os.path.join(run, name)


def load_json(name):
    try:
        with open(path(name)) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        check(False, f"{name} is valid JSON ({e})")
        return None


def tum_lines(name):
    rows = []
    try:
        with open(path(name)) as f:
            for n, line in enumerate(f, 1):
                if line.startswith("#") or not line.strip():
                    continue
                v = [float(x) for x in line.split()]
                if len(v) != 8 or not all(math.isfinite(x) for x in v):
                    check(False, f"{name}:{n} has 8 finite numbers")
                    return rows
                rows.append(v)
    except (OSError, ValueError) as e:
        check(False, f"{name} readable TUM ({e})")
    return rows


leftovers = [f for f in os.listdir(run) if f.endswith(".part")] if os.path.isdir(run) else []
robot = load_json("robot.json")  # kill_robot: its last checkpoint (explorb writes one every 5 s)
sim = load_json("sim.json") if what != "kill_simulator" else None
metrics = load_json("metrics.json")

if what == "loop":
    check(rc == 0, f"mission exit code 0 (got {rc})")
    check(not leftovers, f"no half-written .part file ({leftovers})")
    for name in ["trajectory.tum", "ground_truth.tum", "pose_graph.g2o", "timing.json", "metrics.json", "robot.json",
                 "sim.json", "map.png"]:
        check(os.path.isfile(path(name)) and os.path.getsize(path(name)) > 0, f"{name} present")
    # The sensors' pause (scenario.sh): the drives commanded to zero within 200 ms of the last sample.
    pause = sim.get("sensor_pause") if sim else None
    check(pause is not None, f"sim.json sensor_pause ({pause})")
    if pause:
        zero = pause.get("drives_zero_after_last_sample_s")
        check(pause.get("moving_at_pause") is True, f"the base was moving when the sensors paused ({pause})")
        check(zero is not None and zero <= 0.2,
              f"drives commanded to zero {zero} s after the last camera frame or scan (at most 0.2 s)")
    est, gt = tum_lines("trajectory.tum"), tum_lines("ground_truth.tum")
    check(len(est) > 1000 and len(gt) > 1000, f"trajectories of more than 1000 poses ({len(est)} estimated, {len(gt)} true)")
    with open(path("map.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "map.png is a PNG")
    dopt = subprocess.run([os.path.join(bin_dir, "explorb-dopt"), path("pose_graph.g2o")], capture_output=True, text=True)
    check(dopt.returncode == 0, f"pose_graph.g2o reads back (explorb-dopt: {dopt.stdout.strip().splitlines()[:1]} {dopt.stderr.strip()})")
    if robot:
        check(robot["end_reason"] == "route_done", f"robot.json end_reason route_done (got {robot['end_reason']})")
        check(robot["frames_lost"] == 0, f"tracking never LOST (frames_lost {robot['frames_lost']})")
        check(robot["waypoints_reached"] == robot["waypoints"], f"every waypoint reached ({robot['waypoints_reached']} of {robot['waypoints']})")
        check(robot["loop_closures"] >= 1, f"at least one loop closed (got {robot['loop_closures']})")
        loops = robot.get("loops") or []
        if loops and robot["sim_time_s"] - loops[0]["t_s"] > 5:  # its global BA: 3-4 runs of 1.5 s, 2-3 s of sim time
            check(robot["global_bas"] >= 1, f"the first loop's global BA merged (global_bas {robot['global_bas']})")
    if sim:
        check(sim["collisions"] == 0, f"no collision (sim.json collisions {sim['collisions']})")
    if metrics:
        ate = (metrics.get("ate") or {}).get("rmse_m")
        # Issue 9's bound. Without wheel odometry in tracking this loop measured 0.9-4.6 cm (the pose
        # slid by one plank of the floor at the first corner); with it, the slide is refused.
        check(ate is not None and ate < 0.05, f"ATE RMSE under 5 cm (got {ate})")
    timing = load_json("timing.json")
    if timing:
        mc = [t for t in timing["tasks"] if t["name"] == "motor_control"][0]
        # The task's own deadline misses: runs that ended after their period though their own CPU time
        # would have ended in time are the worker held off its CPU (a VM's host deschedules whole vCPUs
        # for milliseconds): counted apart (misses_preempted), reported, not asserted; so are late
        # wake-ups (skipped releases). EXPLORB_TIMING_PROFILE=strict (a robot computer) asserts all.
        strict = os.environ.get("EXPLORB_TIMING_PROFILE") == "strict"
        own = mc["deadline_misses"] - (0 if strict else mc.get("misses_preempted", 0))
        check(mc["runs"] > 1000 and own == 0, f"motor_control: no deadline miss of its own ({mc})")
else:
    killed_at, noticed_at = float(sys.argv[5]), float(sys.argv[6])
    delay = noticed_at - killed_at
    check(delay <= 1.0, f"noticed within a second of the kill ({delay:.2f} s)")
    if what == "kill_simulator":
        check(rc == 3, f"mission exit code 3, the mission failed (got {rc})")
        if robot:
            check(robot["end_reason"] == "simulator_lost", f"robot.json end_reason simulator_lost (got {robot['end_reason']})")
            check(robot.get("drives_stopped") is True, f"robot.json: drives commanded to zero and disabled ({robot.get('drives_stopped')})")
        check(os.path.isfile(path("trajectory.tum")), "trajectory.tum written")
    else:
        check(rc == 1, f"mission exit code 1, explorb was killed (got {rc})")
        if sim:
            check(sim["end_reason"] == "robot_lost", f"sim.json end_reason robot_lost (got {sim['end_reason']})")
        gt = tum_lines("ground_truth.tum")
        lost_at = sim.get("robot_lost_at_s") if sim else None
        check(lost_at is not None, f"sim.json robot_lost_at_s ({lost_at})")
        if gt and lost_at is not None:
            after = [r for r in gt if r[0] >= lost_at + 0.5]  # the drives stop 250 ms after the master's last frame
            moved = math.hypot(after[-1][1] - after[0][1], after[-1][2] - after[0][2]) if after else None
            check(moved is not None and moved < 0.05, f"the base stopped: {moved} m moved after the robot was lost")
        # The killed robot's run folder holds its last checkpoint (5 s of wall time apart at most).
        if robot:
            check(robot.get("checkpoint") is True and robot.get("end_reason") == "running",
                  f"robot.json is the last checkpoint (checkpoint {robot.get('checkpoint')}, {robot.get('end_reason')})")
        est = tum_lines("trajectory.tum")
        check(len(est) > 100, f"trajectory.tum checkpointed: {len(est)} poses")
        if est and lost_at is not None:
            check(est[-1][0] >= lost_at - 10, f"trajectory.tum up to {est[-1][0]:.1f} s, the robot lost at {lost_at:.1f} s")
        check(os.path.isfile(path("timing.json")), "timing.json checkpointed")
    if metrics:
        files = metrics.get("files", {})
        if what == "kill_simulator":
            check(files.get("sim.json") == "missing", f"metrics.json says sim.json is missing ({files.get('sim.json')})")
        else:
            check(files.get("robot.json") == "ok", f"metrics.json read the checkpoint's robot.json ({files.get('robot.json')})")

print("PASS" if not failures else f"{len(failures)} check(s) failed")
sys.exit(0 if not failures else 1)
