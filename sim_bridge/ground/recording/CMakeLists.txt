# MCAP recording library (https://mcap.dev/spec): the ground station records DDS topics into MCAP
# files and plays them back. Self-contained: no DDS, no compression libraries.
add_library(explorb_mcap STATIC McapWriter.cpp McapReader.cpp)
target_include_directories(explorb_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_mcap PRIVATE explorb_formats explorb_warnings)
