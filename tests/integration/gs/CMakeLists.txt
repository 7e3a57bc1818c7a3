# The ground station against real DDS processes (label "integration").
set(GS_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/gs_tests.sh)
set(domain 120)
foreach(t record_play snapshot command watch)
  add_test(NAME gs_${t} COMMAND ${GS_TESTS} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_CURRENT_BINARY_DIR}/scratch ${t} ${domain})
  set_tests_properties(gs_${t} PROPERTIES LABELS integration TIMEOUT 120 PROCESSORS 2)  # live: alone under ctest -j2
  math(EXPR domain "${domain} + 2")
endforeach()
# A domain id out of Cyclone's 0..232, or not an integer, from --domain or EXPLORB_DDS_DOMAIN: exit 2
# naming it (issue 22, item 3; it was cast to uint32 unchecked, and the variable read with atof).
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
foreach(bad 233 1.5 -1 4294967296)
  add_test(NAME gs_domain_${bad} COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:explorb-gs>|--domain|${bad}|watch"
           -DEXPECT_EXIT=2 "-DEXPECT_OUTPUT=--domain: expected a domain id in 0..232, got \"${bad}\"" -P ${EXPECT})
  set_tests_properties(gs_domain_${bad} PROPERTIES LABELS integration TIMEOUT 30)
endforeach()
add_test(NAME gs_domain_from_the_environment
         COMMAND ${CMAKE_COMMAND} "-DCMD=${CMAKE_COMMAND}|-E|env|EXPLORB_DDS_DOMAIN=7x|$<TARGET_FILE:explorb-gs>|watch"
         -DEXPECT_EXIT=2 "-DEXPECT_OUTPUT=EXPLORB_DDS_DOMAIN: expected a domain id in 0..232, got \"7x\"" -P ${EXPECT})
set_tests_properties(gs_domain_from_the_environment PROPERTIES LABELS integration TIMEOUT 30)
