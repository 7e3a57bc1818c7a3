# The robot's temporary mission: drive through a list of waypoints on its own pose estimate and 2-D
# lidar, with an occupancy grid built from the scans as it goes (there is no map). A plain library:
# no threads, no I/O except the route file loader (start-up only).
find_package(yaml-cpp REQUIRED)
add_library(explorb_nav STATIC RouteFile.cpp LidarGrid.cpp GridPlanner.cpp PathTracker.cpp RouteFollower.cpp Recovery.cpp DepthScan.cpp)
target_include_directories(explorb_nav PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_nav PRIVATE yaml-cpp explorb_warnings)
