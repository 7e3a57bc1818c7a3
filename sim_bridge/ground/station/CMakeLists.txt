# explorb-gs: the ground station (off-board).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

set(msg_dir ${PROJECT_SOURCE_DIR}/drivers/dds/msg/explorb_msgs/msg)
file(GLOB msg_files CONFIGURE_DEPENDS ${msg_dir}/*.msg)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ExplorbMsgSchemas.cpp
  COMMAND ${CMAKE_COMMAND} -DMSG_DIR=${msg_dir} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/ExplorbMsgSchemas.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/GenerateSchemas.cmake
  DEPENDS ${msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/GenerateSchemas.cmake)

add_library(explorb_gs STATIC Schemas.cpp ${CMAKE_CURRENT_BINARY_DIR}/ExplorbMsgSchemas.cpp Recording.cpp
            Watch.cpp Snapshot.cpp Command.cpp)
target_include_directories(explorb_gs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_gs PUBLIC explorb_dds explorb_mcap PRIVATE explorb_formats opencv_core opencv_imgproc opencv_imgcodecs
                      explorb_warnings)

add_executable(explorb-gs Main.cpp)
target_link_libraries(explorb-gs PRIVATE explorb_gs explorb_formats explorb_warnings)
