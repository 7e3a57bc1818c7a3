uint32 id                         # keyframe id
geometry_msgs/Pose pose           # camera in map
bool hallucinated                 # a predicted vertex of a candidate path
