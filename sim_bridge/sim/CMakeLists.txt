# explorb-sim: the simulator bridge (this stage: render).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(explorb-sim Main.cpp)
target_compile_definitions(explorb-sim PRIVATE EXPLORB_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(explorb-sim PRIVATE explorb_sim_world explorb_sim_render opencv_imgproc opencv_imgcodecs explorb_warnings)
