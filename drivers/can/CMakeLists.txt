# drivers/can (issue 5): transport (SocketCAN, cannelloni UDP, in-process virtual bus) and the
# CANopen protocol (no I/O, clock injected). The SDO client, EMCY handling in the master and the
# device layer (CiA 402 drive, differential base) come next.
add_library(explorb_can_transport STATIC
  transport/Transport.cpp transport/Cannelloni.cpp transport/VirtualBus.cpp transport/UdpTransport.cpp
  transport/SocketCanTransport.cpp)
target_include_directories(explorb_can_transport PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_can_transport PUBLIC explorb_rt_queues explorb_rt_sched explorb_rt_time PRIVATE explorb_warnings)

add_library(explorb_can_protocol STATIC protocol/Cia301.cpp protocol/Pdo.cpp protocol/HeartbeatConsumer.cpp)
target_include_directories(explorb_can_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_can_protocol PUBLIC explorb_rt_time PRIVATE explorb_warnings)
