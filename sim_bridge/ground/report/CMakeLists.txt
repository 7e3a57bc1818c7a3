# explorb-report: a simulated run's folder -> metrics.json and map.png (off-board, reads ground truth).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Everything but main(), so that the pieces can be tested directly.
add_library(explorb_report STATIC Json.cpp RunFolder.cpp Metrics.cpp MapImage.cpp CommandLine.cpp)
target_include_directories(explorb_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_report
  PUBLIC explorb_sim_core explorb_sim_world explorb_formats opencv_core nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp explorb_warnings)

add_executable(explorb-report Main.cpp)
target_compile_definitions(explorb-report PRIVATE EXPLORB_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(explorb-report PRIVATE explorb_report opencv_imgcodecs explorb_warnings)
