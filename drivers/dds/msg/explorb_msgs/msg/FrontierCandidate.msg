uint8 CANDIDATE=0
uint8 CHOSEN=1
uint8 UNREACHABLE=2
uint8 BLACKLISTED=3
uint32 id
geometry_msgs/Point position      # m, map
float64 path_length               # m
float64 utility
float64 loop_closure_probability  # 0..1
uint8 status
geometry_msgs/Point[] path        # m, map
