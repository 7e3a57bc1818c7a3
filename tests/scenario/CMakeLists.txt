# Closed-loop scenarios (label "scenario", issue 9): explorb and explorb-sim as two processes
# through toolchain/mission.sh, exactly as the README's main job runs them, on the house world.
# They need ../shared/data (the AWS house) and say so, skipped, when it is missing.
set(MISSION ${PROJECT_SOURCE_DIR}/toolchain/mission.sh)
set(BIN ${CMAKE_BINARY_DIR}/bin)
set(ROUTE ${PROJECT_SOURCE_DIR}/tests/integration/slam/house_loop_ccw.txt)
foreach(name loop kill_simulator kill_robot)
  add_test(NAME scenario_house_${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenario.sh ${name} ${MISSION} ${BIN} ${ROUTE}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name})
  # Real-time runs: alone on the machine. Each uses its own DDS domain (scenario.sh) and CAN ports
  # (mission.sh chooses free ones).
  set_tests_properties(scenario_house_${name} PROPERTIES LABELS scenario RUN_SERIAL TRUE TIMEOUT 420
                       SKIP_RETURN_CODE 77)
endforeach()
