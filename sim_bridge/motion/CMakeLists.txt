# Robot motion: differential-drive kinematics with limits, collisions against the world.
add_library(explorb_sim_motion STATIC Collider.cpp DiffDrive.cpp)
target_include_directories(explorb_sim_motion PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sim_motion PUBLIC explorb_sim_world PRIVATE explorb_warnings)
