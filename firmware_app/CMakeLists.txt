# firmware_app/: the onboard executable `explorb` and its components.
add_subdirectory(slam)
add_subdirectory(graph)
add_subdirectory(decision)
add_subdirectory(mapping)
add_subdirectory(navigation)
add_subdirectory(mission)
add_subdirectory(telemetry)
find_package(yaml-cpp REQUIRED)

# Configuration: options and their YAML loader with validation.
add_library(explorb_config STATIC config/Options.cpp config/ConfigLoader.cpp)
target_include_directories(explorb_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_config PUBLIC explorb_slam_features PRIVATE yaml-cpp explorb_warnings)

# Tasks: thin glue scheduled by realtime/.
add_library(explorb_tasks STATIC tasks/MotorControlTask.cpp tasks/TrackingTask.cpp tasks/LocalMappingTask.cpp tasks/LoopClosingTask.cpp tasks/GraphTask.cpp
            tasks/NavigationTask.cpp tasks/MapFrame.cpp tasks/HealthTask.cpp tasks/TelemetryTask.cpp)
target_link_libraries(explorb_tasks PUBLIC explorb_rt_queues explorb_rt_sched explorb_can_device explorb_sensors
                      explorb_slam_tracking explorb_graph explorb_decision explorb_mission explorb_telemetry explorb_dds PRIVATE explorb_warnings)

# Topology: the task table and the wiring.
add_library(explorb_topology STATIC topology/Deployment.cpp)
target_link_libraries(explorb_topology PUBLIC explorb_tasks explorb_config explorb_rt_sched
                      explorb_rt_startup explorb_dds PRIVATE explorb_warnings)

# App: command line and reports of the binary (a library so tests reach them).
add_library(explorb_app STATIC app/CommandLine.cpp app/Report.cpp app/RunFolder.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(explorb_app PUBLIC explorb_topology PRIVATE explorb_formats nlohmann_json::nlohmann_json explorb_warnings)

configure_file(app/Version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/firmware_app/app/Version.hpp @ONLY)
add_executable(explorb app/Main.cpp)
target_include_directories(explorb PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(explorb PRIVATE explorb_app explorb_warnings)
