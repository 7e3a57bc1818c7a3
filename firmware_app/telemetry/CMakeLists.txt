# Every DDS writer of the robot (SPEC section 4's robot -> ground topics): messages built from plain
# samples in storage fixed at start-up. The tasks fill the samples; nothing here knows them.
add_library(explorb_telemetry STATIC RobotTelemetry.cpp PoseGraphWriter.cpp)
target_include_directories(explorb_telemetry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_telemetry PUBLIC explorb_dds explorb_formats explorb_rt_sched PRIVATE explorb_warnings)
