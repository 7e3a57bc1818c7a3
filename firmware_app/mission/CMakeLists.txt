# What the robot sets out to do: the route mission now (drive through waypoints on its own pose
# estimate, lidar and depth camera); the exploration mission of issue 14 lands here.
add_library(explorb_mission STATIC RouteFollower.cpp)
target_include_directories(explorb_mission PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_mission PUBLIC explorb_navigation PRIVATE explorb_warnings)
