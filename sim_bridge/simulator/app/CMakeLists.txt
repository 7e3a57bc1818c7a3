# explorb-sim: the simulator bridge.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

# The simulation itself and what its commands share (no DDS): world set-up, the event-driven
# simulation, the scripted drive's pieces and the TUM RGB-D recorder.
add_library(explorb_sim_core STATIC
  WorldSetup.cpp Simulation.cpp ImageFiles.cpp Waypoints.cpp TumRecorder.cpp CommandLine.cpp)
target_include_directories(explorb_sim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sim_core
  PUBLIC explorb_sim_world explorb_sim_render explorb_sim_motion explorb_rt_time
  PRIVATE explorb_formats opencv_imgproc opencv_imgcodecs Eigen3::Eigen yaml-cpp explorb_warnings)

# The DDS side: the robot's sensor topics out, rt/cmd_vel in.
add_library(explorb_sim_dds STATIC SensorMessages.cpp DdsBridge.cpp)
target_link_libraries(explorb_sim_dds PUBLIC explorb_sim_core explorb_dds PRIVATE explorb_warnings)

# The wheels over CAN: the emulated drives on a cannelloni UDP link (--can-udp).
add_library(explorb_sim_can STATIC CanWheels.cpp)
target_link_libraries(explorb_sim_can PUBLIC explorb_sim_drives explorb_sim_motion explorb_can_transport PRIVATE explorb_warnings)

add_executable(explorb-sim Main.cpp RenderCommand.cpp RunCommand.cpp DriveCommand.cpp)
target_compile_definitions(explorb-sim PRIVATE EXPLORB_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(explorb-sim PRIVATE explorb_sim_dds explorb_sim_can opencv_imgproc nlohmann_json::nlohmann_json
                      explorb_warnings)
