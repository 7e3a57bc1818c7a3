# sim_bridge/: off-board programs: the ground station (explorb-gs) and, later, the simulator.
add_subdirectory(recording)
add_subdirectory(render)
add_subdirectory(gs)
