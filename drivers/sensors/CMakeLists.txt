# drivers/sensors: sensor inputs from DDS into the real-time core's queues.
add_library(explorb_sensors STATIC CameraInput.cpp ScanInput.cpp)
target_include_directories(explorb_sensors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sensors PUBLIC explorb_dds explorb_rt_queues explorb_rt_time PRIVATE explorb_warnings)
