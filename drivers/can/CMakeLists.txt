# drivers/can (issue 5): transport (SocketCAN, cannelloni UDP, in-process virtual bus). The
# CANopen protocol and device layers come next.
add_library(explorb_can_transport STATIC
  transport/Transport.cpp transport/Cannelloni.cpp transport/VirtualBus.cpp transport/UdpTransport.cpp
  transport/SocketCanTransport.cpp)
target_include_directories(explorb_can_transport PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_can_transport PUBLIC explorb_rt_queues explorb_rt_sched explorb_rt_time PRIVATE explorb_warnings)
