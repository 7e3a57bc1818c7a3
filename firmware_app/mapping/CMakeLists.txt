# What the robot knows of the space around it: the lidar's occupancy grid and the depth camera's
# virtual scan (the octomap, its 2-D grid and the frontiers of issue 12 land here). Plain
# libraries: no threads, no I/O.
add_library(explorb_mapping STATIC LidarGrid.cpp DepthScan.cpp)
target_include_directories(explorb_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_mapping PRIVATE explorb_warnings)
