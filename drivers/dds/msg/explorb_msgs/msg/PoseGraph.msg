# rt/explorb/pose_graph, 1 Hz, transient local: the weighted pose graph.
std_msgs/Header header            # frame_id map
PoseGraphVertex[] vertices
PoseGraphEdge[] edges
float64 log_spanning_trees        # log t(G)
float64 d_optimality              # (|V| t(G))^(1/|V|)
