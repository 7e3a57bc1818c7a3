# Ray-cast sensors: one Embree scene, the Kinect-class RGB-D camera and the 2D lidar.
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(explorb_sim_render STATIC RayScene.cpp Sensors.cpp)
target_include_directories(explorb_sim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sim_render PUBLIC embree opencv_core PRIVATE opencv_imgproc explorb_warnings)
# No errno from sqrt/floor: lets the per-pixel loops vectorise and inline them (nothing reads errno).
target_compile_options(explorb_sim_render PRIVATE -fno-math-errno)
