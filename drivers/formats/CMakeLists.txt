# The floor the robot and the off-board tools both stand on: the files they exchange (TUM datasets
# and trajectories, the weighted pose graph and g2o, the route file), the trajectory error, atomic
# file writing, and the command line every program reads (on CLI11, which stays inside: PRIVATE).
# Plain functions: no threads, no DDS, no CAN.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
add_library(explorb_formats STATIC AtomicFile.cpp Tum.cpp Ate.cpp PoseGraph.cpp G2o.cpp RouteFile.cpp CommandLine.cpp)
target_include_directories(explorb_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_formats PUBLIC Eigen3::Eigen PRIVATE yaml-cpp CLI11::CLI11 explorb_warnings)
