# The weighted pose graph and D-optimality (issue 8, SPEC section 5).
add_library(explorb_graph STATIC PoseGraph.cpp SpanningTrees.cpp Extraction.cpp IncrementalExtraction.cpp G2o.cpp)
target_include_directories(explorb_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_graph PUBLIC explorb_slam_ba explorb_slam_tracking PRIVATE explorb_warnings)
add_subdirectory(tools)
