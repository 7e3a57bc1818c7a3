# rt/explorb/state, 5 Hz: mission and tracking state, pose, counters.
uint8 IDLE=0
uint8 EXPLORING=1
uint8 PAUSED=2
uint8 RECOVERING=3
uint8 RETURNING=4
uint8 DONE=5
uint8 STOPPED=6
uint8 FAULT=7
uint8 TRACKING_NOT_INITIALIZED=0
uint8 TRACKING_OK=1
uint8 TRACKING_LOST=2
std_msgs/Header header            # frame_id map
uint8 mission_state
uint8 tracking_state
geometry_msgs/Pose pose           # base_link in map, m
geometry_msgs/Twist velocity      # commanded, base_link, m/s, rad/s
float64 distance_travelled        # m, wheel odometry
uint32 keyframes
uint32 map_points
uint32 loop_closures
uint32 frontiers
uint64 frames_dropped
