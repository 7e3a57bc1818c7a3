# Robot motion: differential-drive kinematics with limits, collisions against the world, and the
# scripted drives' planner and path follower.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(explorb_sim_motion STATIC Collider.cpp DiffDrive.cpp PathPlanner.cpp PathFollower.cpp)
target_include_directories(explorb_sim_motion PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sim_motion PUBLIC explorb_sim_world PRIVATE opencv_imgproc explorb_warnings)
