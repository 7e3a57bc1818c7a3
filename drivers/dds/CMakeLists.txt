# drivers/dds: the project's DDS interfaces on Cyclone DDS 0.10 (C API).
find_package(CycloneDDS 0.10 REQUIRED)

# IDL -> C (idlc emits C; compiled once in one static library). Final types, XCDR1, keyless:
# what ROS 2's rmw_cyclonedds reads.
set(EXPLORB_IDL builtin_interfaces std_msgs geometry_msgs sensor_msgs nav_msgs rosgraph_msgs explorb_msgs)
list(TRANSFORM EXPLORB_IDL PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/idl/ OUTPUT_VARIABLE idl_files)
list(TRANSFORM idl_files APPEND .idl)
idlc_generate(TARGET explorb_dds_idl_gen FILES ${idl_files} DEFAULT_EXTENSIBILITY final
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl)
# PRIVATE: idlc's target carries the .c as INTERFACE sources, which would be compiled again in
# every target linking it; only its include directory is passed on.
add_library(explorb_dds_types STATIC)
target_link_libraries(explorb_dds_types PRIVATE explorb_dds_idl_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(explorb_dds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The C++ layer: RAII entities, participant with the embedded configuration, QoS profiles,
# typed writers/readers (Endpoint.hpp, header-only templates), sample validation.
add_library(explorb_dds STATIC NetworkTrace.cpp Participant.cpp Qos.cpp RawTopic.cpp Types.cpp Validation.cpp)
target_include_directories(explorb_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_dds PUBLIC explorb_dds_types PRIVATE explorb_warnings)
