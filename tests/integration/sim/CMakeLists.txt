# explorb-sim's command line (label "integration").
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
set(SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set(SIM $<TARGET_FILE:explorb-sim>)
add_test(NAME sim_render_procedural COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--world|procedural|--seed|3|--pose|0|0|0.5|--out|${SCRATCH}/procedural"
         -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=procedural-3: [0-9]+ models.*rendered at \\(0.00, 0.00, 0.50 rad\\)" -P ${EXPECT})
add_test(NAME sim_render_house COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--world|house|--pose|0|0|0|--noise|off|--out|${SCRATCH}/house"
         -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=small_house: 87 models, 147764 visual.*2 substitutions.*aws_Carpet_01.png missing" -P ${EXPECT})
add_test(NAME sim_render_missing_world COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--world|/nonexistent/x.world|--out|${SCRATCH}/none"
         -DEXPECT_EXIT=1 "-DEXPECT_OUTPUT=/nonexistent/x.world" -P ${EXPECT})
add_test(NAME sim_render_bad_pose COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--pose|1|two|3|--out|${SCRATCH}/none" -DEXPECT_EXIT=2
         "-DEXPECT_OUTPUT=--pose expects three numbers X Y YAW" -P ${EXPECT})
# The images a render leaves: 8-bit colour, 16-bit depth, the scan plot.
add_test(NAME sim_render_outputs COMMAND ${CMAKE_COMMAND} -DDIR=${SCRATCH}/procedural -P ${CMAKE_CURRENT_SOURCE_DIR}/check_render.cmake)
set_tests_properties(sim_render_outputs PROPERTIES DEPENDS sim_render_procedural)
set_tests_properties(sim_render_procedural sim_render_house sim_render_missing_world sim_render_bad_pose sim_render_outputs
                     PROPERTIES LABELS integration TIMEOUT 120)
# A clone without ../shared has no AWS worlds: the house test says so and is skipped, not failed.
set_tests_properties(sim_render_house PROPERTIES SKIP_REGULAR_EXPRESSION "no AWS worlds under")
