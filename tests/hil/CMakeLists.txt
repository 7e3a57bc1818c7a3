# Hardware-in-the-loop tests (label "hil"): real SocketCAN on vcan0 inside a throwaway QEMU VM
# (toolchain/vcan-vm.sh), because the development and CI kernels have no AF_CAN. The first run
# downloads the Debian kernel package into ~/.cache/explorb-vcan-vm (about 10 s); later runs
# boot in about 3 s. Run them with `ctest --preset release -L hil`.

# A raw CAN socket sends frames and receives them back; exits 3 on a host without AF_CAN.
add_executable(hil_can_smoke CanSmoke.cpp)
target_link_libraries(hil_can_smoke PRIVATE explorb_warnings)

add_test(NAME hil_vcan_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/toolchain/vcan-vm.sh --timeout 120 --
                 ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:hil_can_smoke>)
set_tests_properties(hil_vcan_smoke PROPERTIES LABELS "hil" TIMEOUT 300 RUN_SERIAL TRUE)

# The project's SocketCAN transport on a real vcan0: delivery, filters, link down and up again.
add_executable(hil_can_transport TransportCheck.cpp)
target_include_directories(hil_can_transport PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_can_transport PRIVATE explorb_can_transport explorb_warnings)
add_test(NAME hil_can_transport_on_vcan
         COMMAND ${PROJECT_SOURCE_DIR}/toolchain/vcan-vm.sh --timeout 120 --
                 ${CMAKE_CURRENT_SOURCE_DIR}/transport.sh $<TARGET_FILE:hil_can_transport>)
set_tests_properties(hil_can_transport_on_vcan PROPERTIES LABELS "hil" TIMEOUT 300 RUN_SERIAL TRUE)

# The wheel-drive control path on a real vcan0: tests/integration/can's scenarios, candump as the
# outside witness (start-up order, SYNC rate), and 10 s under cangen's random traffic.
add_test(NAME hil_drives_on_vcan
         COMMAND ${PROJECT_SOURCE_DIR}/toolchain/vcan-vm.sh --timeout 240 --
                 ${CMAKE_CURRENT_SOURCE_DIR}/drives.sh $<TARGET_FILE:can_scenarios>)
set_tests_properties(hil_drives_on_vcan PROPERTIES LABELS "hil" TIMEOUT 400 RUN_SERIAL TRUE)
