# The wheel-drive control path end to end (label "integration"): the master's own code against the
# emulated drives, on the in-process virtual bus and on CAN over UDP (the SocketCAN run is in hil).
add_executable(can_scenarios CanScenarios.cpp)
target_include_directories(can_scenarios PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_scenarios PRIVATE explorb_tasks explorb_sim_drives explorb_can_transport Threads::Threads explorb_warnings)
add_test(NAME can_scenarios_virtual_bus COMMAND can_scenarios --transport virtual)
add_test(NAME can_scenarios_udp COMMAND can_scenarios --transport udp --port 24100)
set_tests_properties(can_scenarios_virtual_bus can_scenarios_udp PROPERTIES LABELS integration TIMEOUT 120)
