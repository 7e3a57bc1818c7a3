# explorb-report on synthetic run folders (label "integration"): metrics.json and map.png from a
# known 0.03 m offset, and the missing, malformed, empty, no-folder and usage cases.
set(REPORT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/report_tests.sh)
foreach(t synthetic missing_trajectory malformed_line malformed_optional empty_trajectory no_folder usage)
  add_test(NAME report_${t} COMMAND ${REPORT_TESTS} $<TARGET_FILE:explorb-report> ${CMAKE_CURRENT_BINARY_DIR}/scratch ${t})
  set_tests_properties(report_${t} PROPERTIES LABELS integration TIMEOUT 60)
endforeach()
