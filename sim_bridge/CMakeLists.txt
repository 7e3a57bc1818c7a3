# sim_bridge/: the off-board programs. They talk to the robot only over DDS and CAN, and include
# nothing of firmware_app/ (what both sides read and write is in drivers/formats/).
#   simulator/  the world, ray-cast sensors, motion, emulated drives and explorb-sim (the bridge)
#   ground/     the ground station explorb-gs, MCAP recording, and explorb-report
add_subdirectory(simulator)
add_subdirectory(ground)
