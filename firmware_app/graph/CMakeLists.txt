# The weighted pose graph extracted from the SLAM map (issue 8, SPEC section 5): the camera-point
# Hessian, the Schur complement, and its incremental upkeep between snapshots.
add_library(explorb_graph STATIC Extraction.cpp IncrementalExtraction.cpp)
target_include_directories(explorb_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_graph PUBLIC explorb_formats explorb_slam_ba explorb_slam_tracking PRIVATE explorb_warnings)
