# explorb-dopt's command line (label "integration"): a 4-cycle of unit informations (each edge of
# weight D-opt(I) = 1) has t(G) = 4, D-opt = (4 * 4)^(1/4) = 2; anchored at vertex 0 its Laplacian
# is the path [[2,-1,0],[-1,2,-1],[0,-1,2]]: eigenvalues 2 - sqrt(2), 2, 2 + sqrt(2), so
# A-opt = 3 / 2.5 = 1.2 and E-opt = 2 - sqrt(2).
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
set(DOPT $<TARGET_FILE:explorb-dopt>)
set(UNIT "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1")
set(CYCLE ${CMAKE_CURRENT_BINARY_DIR}/cycle4.g2o)
file(WRITE ${CYCLE} "# a unit square, one unit information per side\n"
     "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
     "VERTEX_SE3:QUAT 2 1 1 0 0 0 0 1\nVERTEX_SE3:QUAT 3 0 1 0 0 0 0 1\n"
     "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 ${UNIT}\nEDGE_SE3:QUAT 1 2 0 1 0 0 0 0 1 ${UNIT}\n"
     "EDGE_SE3:QUAT 2 3 -1 0 0 0 0 0 1 ${UNIT}\nEDGE_SE3:QUAT 3 0 0 -1 0 0 0 0 1 ${UNIT}\n")
set(SPLIT ${CMAKE_CURRENT_BINARY_DIR}/split.g2o)  # two pairs: no spanning tree
file(WRITE ${SPLIT} "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
     "VERTEX_SE3:QUAT 2 1 1 0 0 0 0 1\nVERTEX_SE3:QUAT 3 0 1 0 0 0 0 1\n"
     "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 ${UNIT}\nEDGE_SE3:QUAT 2 3 -1 0 0 0 0 0 1 ${UNIT}\n")
set(BAD ${CMAKE_CURRENT_BINARY_DIR}/bad.g2o)
file(WRITE ${BAD} "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n\nEDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0\n")

# explorb_dopt_test(NAME EXIT REGEX ARGS...)
function(explorb_dopt_test name exit regex)
  list(JOIN ARGN "|" args)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${DOPT}|${args}" -DEXPECT_EXIT=${exit} "-DEXPECT_OUTPUT=${regex}" -P ${EXPECT})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 60)
endfunction()

explorb_dopt_test(graph_dopt_cycle 0
                  "vertices: 4\nedges: 4\nuninformative_edges: 0\nconnected: true\nlog_spanning_trees: 1\\.38629436[0-9]*\nd_optimality: (2|1\\.99999999[0-9]*|2\\.00000000[0-9]*)\n"
                  ${CYCLE})
explorb_dopt_test(graph_dopt_cycle_all 0
                  "a_optimality: (1\\.2|1\\.19999999[0-9]*|1\\.20000000[0-9]*)\ne_optimality: 0\\.58578643[0-9]*\n" ${CYCLE} --all)
explorb_dopt_test(graph_dopt_cycle_json 0
                  "^{\"vertices\":4,\"edges\":4,\"uninformative_edges\":0,\"connected\":true,\"log_spanning_trees\":1\\.38629436[0-9]*,\"d_optimality\":[0-9.]+}\n$"
                  --json ${CYCLE})
explorb_dopt_test(graph_dopt_disconnected_json 0
                  "\"connected\":false,\"log_spanning_trees\":null,\"d_optimality\":0,\"a_optimality\":0,\"e_optimality\":0}"
                  ${SPLIT} --json --all)
explorb_dopt_test(graph_dopt_bad_file 1
                  "bad\\.g2o:3: EDGE_SE3:QUAT with 12 values \\(expected EDGE_SE3:QUAT from to x y z qx qy qz qw" ${BAD})
explorb_dopt_test(graph_dopt_missing_file 1 "/nonexistent\\.g2o: cannot open" /nonexistent.g2o)
explorb_dopt_test(graph_dopt_usage 2 "explorb-dopt: unknown argument '--bogus'\nusage: explorb-dopt FILE\\.g2o" ${CYCLE} --bogus)
explorb_dopt_test(graph_dopt_no_file 2 "no g2o file given\nusage: explorb-dopt" --json)
explorb_dopt_test(graph_dopt_help 0 "^usage: explorb-dopt FILE\\.g2o \\[--json\\] \\[--all\\]" --help)
