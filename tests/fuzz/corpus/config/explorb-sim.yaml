# explorb against explorb-sim, by hand (toolchain/mission.sh writes the same into each run folder):
#   build/bin/explorb-sim run --world house --rtf 0.5 --can-udp 20001 20000 --run-dir runs/manual &
#   build/bin/explorb --config firmware_app/config/explorb-sim.yaml
# from the repository root. Keys not given keep explorb.yaml's defaults.
run: {duration_s: 0, output_dir: runs/manual}
can: {transport: udp, udp_local_port: 20000, udp_remote_host: 127.0.0.1, udp_remote_port: 20001}
slam: {enabled: true}
clock: {source: rt_clock}
mission: {mode: route, route: ../shared/data/worlds/small-house/routes/route.yaml, start_x: 0, start_y: 0, start_yaw: 0}
