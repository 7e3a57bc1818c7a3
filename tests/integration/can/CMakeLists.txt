# The wheel-drive control path end to end (label "integration"): the master's own code against the
# emulated drives, on the in-process virtual bus and on CAN over UDP (the SocketCAN run is in hil).
add_executable(can_scenarios CanScenarios.cpp)
target_include_directories(can_scenarios PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_scenarios PRIVATE explorb_tasks explorb_sim_drives explorb_can_transport Threads::Threads explorb_warnings)
add_test(NAME can_scenarios_virtual_bus COMMAND can_scenarios --transport virtual)
add_test(NAME can_scenarios_udp COMMAND can_scenarios --transport udp)  # on two ports free when it runs
set_tests_properties(can_scenarios_virtual_bus can_scenarios_udp PROPERTIES LABELS integration TIMEOUT 120)

# The two real programs over CAN on UDP: explorb configures and starts explorb-sim's emulated
# drives at start-up, runs motor_control, and leaves them shut down when it exits.
add_test(NAME can_explorb_drives_explorb_sim
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/explorb_drives_sim.sh $<TARGET_FILE:explorb> $<TARGET_FILE:explorb-sim>
                 ${CMAKE_CURRENT_BINARY_DIR}/explorb-drives-sim 131)
set_tests_properties(can_explorb_drives_explorb_sim PROPERTIES LABELS integration TIMEOUT 120)
# Live: processes on timers with rates or delays asserted; each runs alone under `ctest -j2`.
set_tests_properties(can_scenarios_virtual_bus can_scenarios_udp can_explorb_drives_explorb_sim PROPERTIES PROCESSORS 2)
