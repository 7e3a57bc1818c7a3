#!/usr/bin/env bash
# One simulated mission: explorb-sim (the world, its sensors over DDS, the wheel drives on CAN over
# UDP) and explorb (the robot: SLAM, route follower, motor_control, telemetry) as two processes,
# with explorb-gs watch on a terminal, progress lines otherwise; at the end explorb-report turns the
# run folder into metrics.json and map.png. toolchain/run.sh builds first and calls this.
#
#   toolchain/mission.sh [house|bookstore|procedural] [--rtf R] [--route FILE] [--pose X Y YAW]
#                        [--out DIR] [--domain N] [--ports LOCAL REMOTE] [--bin DIR] [--no-watch]
#                        [--duration S] [--pause-sensors AT S]
#
# Stopping: at the end of the route explorb stops itself; Ctrl-C (or SIGTERM) stops explorb first
# (its drives get zero velocity and are disabled), then the simulator. If either program dies, the
# other notices within a second and ends (the robot stops its wheels; the simulator's drives stop
# on their own) and the run folder says why. No process outlives this script.
# Exit code: explorb's (0 route done or stopped, 3 the mission failed), or 1 when a program could
# not start, or explorb was killed.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

world="" rtf="" route="" out="" domain="${EXPLORB_DOMAIN:-0}" bin="$root/build/bin" watch=auto duration=0
pose=(0 0 0) ports=() pause=()
usage() { sed -n '6,9p' "$0" | sed 's/^# \{0,3\}//'; }
while (($#)); do
  case "$1" in
    house|bookstore|procedural) world="$1" ;;
    --rtf) rtf="${2:?--rtf needs a value}"; shift ;;
    --route) route="${2:?--route needs a file}"; shift ;;
    --pose) pose=("${2:?}" "${3:?}" "${4:?--pose needs X Y YAW}"); shift 3 ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    --domain) domain="${2:?--domain needs a number}"; shift ;;
    --ports) ports=("${2:?}" "${3:?--ports needs LOCAL REMOTE}"); shift 2 ;;
    --bin) bin="${2:?--bin needs a folder}"; shift ;;
    --no-watch) watch=no ;;
    --duration) duration="${2:?--duration needs seconds}"; shift ;;
    --pause-sensors) pause=(--pause-sensors "${2:?}" "${3:?--pause-sensors needs AT S}"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "mission.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done

data="${EXPLORB_DATA_DIR:-$root/../shared/data}"
if [[ -z "$world" ]]; then
  if [[ -d "$data/worlds/small-house" ]]; then world=house; else world=procedural; fi
fi
case "$world" in
  house) folder=small-house ;;
  bookstore) folder=bookstore ;;
  procedural) folder="" ;;
esac
if [[ -n "$folder" && ! -d "$data/worlds/$folder" ]]; then
  echo "mission.sh: the $world world is not in $data/worlds/$folder (set EXPLORB_DATA_DIR); using the procedural world" >&2
  world=procedural folder=""
fi
if [[ -z "$route" ]]; then
  if [[ -n "$folder" ]]; then route="$data/worlds/$folder/routes/route.yaml"; else route=""; fi
fi
if [[ -z "$rtf" ]]; then
  # Measured on 2 cores: at 0.5 every task keeps its budget (README, issue 9's figures); more cores, real time.
  if (($(nproc) <= 2)); then rtf=0.5; else rtf=1.0; fi
fi
out="${out:-$root/runs/$world-$(date +%Y%m%d-%H%M%S)}"
if [[ -e "$out/robot.json" || -e "$out/sim.json" ]]; then
  echo "mission.sh: $out already holds a run; choose another --out" >&2
  exit 2
fi
mkdir -p "$out"
for b in explorb explorb-sim explorb-report; do
  [[ -x "$bin/$b" ]] || { echo "mission.sh: $bin/$b is missing (build first: toolchain/run.sh builds it)" >&2; exit 1; }
done

# The procedural world has no route file: the simulator writes the waypoints it would drive.
if [[ -z "$route" ]]; then
  route="$out/route.txt"
  "$bin/explorb-sim" route --world "$world" --pose "${pose[@]}" --out "$route" >/dev/null || exit 1
fi

# CAN over UDP on two ports free now (unless --ports), so runs side by side never share one.
if ((${#ports[@]} == 0)); then
  read -r -a ports < <(python3 "$root/toolchain/free_udp_ports.py" 2) || { echo "mission.sh: no free UDP ports" >&2; exit 1; }
fi

cat >"$out/explorb.yaml" <<EOF
# written by toolchain/mission.sh for this run
run: {duration_s: $duration, output_dir: "$out"}
dds: {domain_id: $domain}
can: {transport: udp, udp_local_port: ${ports[0]}, udp_remote_host: 127.0.0.1, udp_remote_port: ${ports[1]}}
slam: {enabled: true}
clock: {source: rt_clock}
mission: {mode: route, route: "$route", start_x: ${pose[0]}, start_y: ${pose[1]}, start_yaw: ${pose[2]}}
EOF

echo "mission: world $world, route $route, real-time factor $rtf ($(nproc) cores), DDS domain $domain"
echo "run folder: $out"

sim_pid="" robot_pid="" watch_pid="" tail_pid=""
stop_helpers() {  # the watch, and the progress pipe with its children
  for p in $watch_pid $tail_pid; do pkill -P "$p" 2>/dev/null; kill "$p" 2>/dev/null; { wait "$p"; } 2>/dev/null; done
  watch_pid="" tail_pid=""
}
cleanup() {
  stop_helpers
  # The robot first: zero velocity and disabled drives, then the world.
  [[ -n "$robot_pid" ]] && kill -INT "$robot_pid" 2>/dev/null && wait "$robot_pid" 2>/dev/null
  [[ -n "$sim_pid" ]] && kill -INT "$sim_pid" 2>/dev/null && wait "$sim_pid" 2>/dev/null
  for p in $watch_pid $tail_pid $robot_pid $sim_pid; do kill -KILL "$p" 2>/dev/null; done
}
interrupted=0
trap 'interrupted=1' INT TERM
trap cleanup EXIT

"$bin/explorb-sim" run --world "$world" --pose "${pose[@]}" --rtf "$rtf" --domain "$domain" \
  --can-udp "${ports[1]}" "${ports[0]}" --run-dir "$out" "${pause[@]}" >"$out/sim.log" 2>&1 &
sim_pid=$!
for _ in $(seq 1 300); do  # the world loads (AWS meshes: a few seconds)
  grep -q '^running on DDS domain' "$out/sim.log" 2>/dev/null && break
  kill -0 "$sim_pid" 2>/dev/null || break
  sleep 0.1
done
if ! grep -q '^running on DDS domain' "$out/sim.log"; then
  echo "mission.sh: explorb-sim did not start:" >&2; tail -5 "$out/sim.log" >&2; exit 1
fi

"$bin/explorb" --config "$out/explorb.yaml" >"$out/explorb.log" 2>&1 &
robot_pid=$!
if [[ "$watch" == auto && -t 1 && -x "$bin/explorb-gs" ]]; then
  "$bin/explorb-gs" --domain "$domain" watch &
  watch_pid=$!
else
  (tail -n +1 -F "$out/explorb.log" 2>/dev/null | grep --line-buffered -E '^(progress|run ended|explorb:)') &
  tail_pid=$!
fi

# Wait until one of the two ends (or Ctrl-C), then stop the other.
robot_rc="" sim_rc=""
while ((interrupted == 0)); do
  if ! kill -0 "$robot_pid" 2>/dev/null; then wait "$robot_pid"; robot_rc=$?; robot_pid=""; break; fi
  if ! kill -0 "$sim_pid" 2>/dev/null; then wait "$sim_pid"; sim_rc=$?; sim_pid=""; break; fi
  sleep 0.2
done
if [[ -n "$robot_pid" ]]; then
  # The simulator ended (or Ctrl-C): explorb notices the silent rt/clock by itself; a signal is quicker.
  if ((interrupted)); then kill -INT "$robot_pid" 2>/dev/null; fi
  for _ in $(seq 1 100); do kill -0 "$robot_pid" 2>/dev/null || break; sleep 0.1; done
  kill -INT "$robot_pid" 2>/dev/null
  wait "$robot_pid"; robot_rc=$?; robot_pid=""
fi
if [[ -n "$sim_pid" ]]; then
  # explorb ended: its drives were disabled (or, if it died, they stop by themselves and the
  # simulator notices the silent bus within 0.5 s and ends on its own, saying so in sim.json).
  if ((robot_rc > 128)); then
    for _ in $(seq 1 30); do kill -0 "$sim_pid" 2>/dev/null || break; sleep 0.1; done
  fi
  kill -INT "$sim_pid" 2>/dev/null
  wait "$sim_pid"; sim_rc=$?; sim_pid=""
fi
stop_helpers
echo "explorb exit code $robot_rc, explorb-sim exit code $sim_rc" | tee "$out/exit-codes.txt"

"$bin/explorb-report" "$out" --world "$world" ${EXPLORB_DATA_DIR:+--data "$EXPLORB_DATA_DIR"} | tee "$out/report.txt"
if ((robot_rc > 128)); then exit 1; fi  # killed
exit "$robot_rc"
