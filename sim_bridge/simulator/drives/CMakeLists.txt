# Emulated CANopen wheel drives (issue 5): the drive side of SPEC section 4's CAN link (NMT slave,
# heartbeat, expedited SDO server, PDOs, the CiA 402 state machine, a motor model, fault injection),
# and a host for several of them on one transport. Used by the simulator and by tests of the master.
add_library(explorb_sim_drives STATIC
  MotorModel.cpp PowerStateMachine.cpp EmulatedDrive.cpp EmulatedDriveSdo.cpp DriveBus.cpp)
target_include_directories(explorb_sim_drives PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sim_drives PUBLIC explorb_can_protocol explorb_can_transport PRIVATE explorb_warnings)
