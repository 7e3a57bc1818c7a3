# sim_bridge/: explorb-sim and explorb-gs (issues 3 and 4). Nothing is built here yet.
