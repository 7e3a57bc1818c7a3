# explorb-dopt: log t(G) and the D-optimality (and with --all A- and E-optimality) of a g2o pose graph.
add_executable(explorb-dopt Dopt.cpp)
target_link_libraries(explorb-dopt PRIVATE explorb_decision explorb_formats explorb_warnings)
