# The ground station against real DDS processes (label "integration").
set(GS_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/gs_tests.sh)
set(domain 120)
foreach(t record_play snapshot command watch)
  add_test(NAME gs_${t} COMMAND ${GS_TESTS} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_CURRENT_BINARY_DIR}/scratch ${t} ${domain})
  set_tests_properties(gs_${t} PROPERTIES LABELS integration TIMEOUT 120)
  math(EXPR domain "${domain} + 2")
endforeach()
