# sim_bridge/: off-board programs: the simulator (explorb-sim) and the ground station (explorb-gs).
add_subdirectory(recording)
add_subdirectory(render)
add_subdirectory(motion)
add_subdirectory(world)
add_subdirectory(drives)
add_subdirectory(sim)
add_subdirectory(gs)
add_subdirectory(report)
