# explorb onboard configuration. Every key is optional; the values here are the defaults.
# A wrong key, type or range stops the program with exit code 2 and a message naming the entry.
run:
  duration_s: 3.0          # how long --self-check runs, s (0..86400); without --self-check 0 = until Ctrl-C
  output_dir: ""           # the run folder, written at the end (trajectory.tum, pose_graph.g2o, timing.json,
                           # robot.json); "" = none. Written as DIR/NAME.part, renamed when complete
  finish_timeout_s: 120    # after the route (0..3600 s): a closed loop's global BA finishes and is merged before
                           # the map is written (ORB-SLAM2 waits for it at shutdown too), for at most this long
realtime:
  lock_memory: true        # mlockall(MCL_CURRENT|MCL_FUTURE) at start-up (warns if refused)
  prefault_heap_mib: 64    # heap touched at start-up so later allocations never page-fault, MiB (0..4096)
  sched_fifo: true         # give workers the task table's SCHED_FIFO priorities (warns if refused)
  cpu_affinity: true       # pin workers to the task table's CPUs (warns if refused)
  cpu_latency_qos: true    # hold /dev/cpu_dma_latency at 0 us: no deep CPU idle states (warns if refused)
dds:
  domain_id: 0             # DDS domain, 0..232
  deployment_xml: ""       # Cyclone XML fragment or file:// URI over the embedded localhost-only
                           # configuration; CYCLONEDDS_URI, if set, is applied after it
can:
  transport: none          # the wheel drives' bus: none (no drives), udp (cannelloni over UDP, e.g. to
                           # explorb-sim), socketcan (a real or virtual CAN interface)
  interface: can0          # SocketCAN interface (transport socketcan)
  udp_local_port: 20000    # where this end listens (transport udp), 1..65535
  udp_remote_host: 127.0.0.1  # the peer: explorb-sim or a cannelloni bridge (IPv4)
  udp_remote_port: 20001   # 1..65535
  left_node: 1             # CANopen node id of the left wheel drive, 1..127
  right_node: 2            # CANopen node id of the right wheel drive, 1..127
  counts_per_rev: 4096     # encoder counts per wheel revolution (the drives' velocity unit is counts/s)
camera:                    # the RGB-D camera (SPEC section 6: the Kinect v1)
  width: 640               # frame size, px: frames of another size are refused
  height: 480
  fx: 525                  # the pinhole, px
  fy: 525
  cx: 319.5
  cy: 239.5
  baseline: 0.0762         # the depth's virtual stereo baseline, m (bf = baseline * fx; TUM: bf 40 at fx 525)
slam:
  enabled: false           # track the RGB-D camera from DDS (rt/camera/{color,depth}/image_raw, depth 16UC1
                           # in mm): tracking and local_mapping tasks; false: they idle
  orb:                     # the ORB extractor and the scale pyramid every task weighs observations by
    features: 1000         # keypoints per frame, over all levels (50..20000)
    scale_factor: 1.2      # between pyramid levels (1.05..2)
    levels: 8              # pyramid levels (1..16)
    fast_threshold: 20     # FAST threshold (1..254)
    fast_min_threshold: 7  # for cells without a corner at fast_threshold (at most fast_threshold)
  wheel_odometry: true     # the drives' wheel odometry predicts each frame's pose, constrains it in the pose
                           # optimisation and refuses a visual pose that disagrees; a view that does not
                           # track coasts on it for 1 s before LOST (only when the drives run)
clock:
  source: monotonic        # monotonic (on the robot) | rt_clock: follow the simulator's rt/clock (ROS use_sim_time):
                           # the mission, the drives' CANopen timing and every stamp run in simulation time;
                           # periods and budgets stay on CLOCK_MONOTONIC
  lost_after_s: 0.5        # rt_clock silent this long (wall s, 0.1..60): the simulator is gone, the robot stops
mission:
  mode: none               # none: hold still | route: drive mission.route's waypoints, planning on the lidar
                           # (rt/scan) and the SLAM pose; the run ends when the last one is reached
  route: ""                # a world's routes/route.yaml (aws route_manager format) or "x y" lines, map frame
  start_x: 0               # the base's start pose in the map frame, m, m, rad: the SLAM's origin
  start_y: 0
  start_yaw: 0
  max_linear: 0.2          # m/s (0.01..2): the paper's limit
  max_angular: 0.5         # rad/s (0.01..5)
  lost_timeout_s: 10       # tracking LOST this long (s) ends the mission with a stop (SPEC section 8)
