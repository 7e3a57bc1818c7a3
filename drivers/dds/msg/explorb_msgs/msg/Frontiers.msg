# rt/explorb/frontiers, per decision.
std_msgs/Header header            # frame_id map
FrontierCandidate[] candidates
int32 chosen_id                   # -1 none
int64 decision_time_ns
