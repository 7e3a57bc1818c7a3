# drivers/can (issue 5): transport (SocketCAN, cannelloni UDP, in-process virtual bus) and the
# CANopen protocol (no I/O, clock injected) and the device layer (CiA 402 drive, differential base).
add_library(explorb_can_transport STATIC
  transport/Transport.cpp transport/Cannelloni.cpp transport/VirtualBus.cpp transport/UdpTransport.cpp
  transport/SocketCanTransport.cpp)
target_include_directories(explorb_can_transport PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_can_transport PUBLIC explorb_rt_queues explorb_rt_sched explorb_rt_time PRIVATE explorb_warnings)

add_library(explorb_can_protocol STATIC
  protocol/Cia301.cpp protocol/Pdo.cpp protocol/HeartbeatConsumer.cpp protocol/Sdo.cpp protocol/SdoClient.cpp
  protocol/Cia402.cpp)
target_include_directories(explorb_can_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_can_protocol PUBLIC explorb_rt_time PRIVATE explorb_warnings)

add_library(explorb_can_device STATIC
  device/Cia402Drive.cpp device/DiffBase.cpp device/BaseController.cpp device/DriveSetup.cpp device/DriveRestart.cpp)
target_include_directories(explorb_can_device PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_can_device PUBLIC explorb_can_protocol explorb_can_transport PRIVATE explorb_warnings)
