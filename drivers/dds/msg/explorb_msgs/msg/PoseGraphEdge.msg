uint8 COVISIBILITY=0
uint8 ODOMETRY=1
uint8 LOOP_CLOSURE=2
uint32 from_id
uint32 to_id
uint8 kind
float64 weight                    # D-opt of the edge's 6x6 information
uint32 shared_observations
