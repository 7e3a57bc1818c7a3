# Integration tests of real processes (label "integration"). At this stage: the onboard binary's
# command line, configuration errors and start-up self-check.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set(SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${SCRATCH})

# explorb_cli_test(NAME EXIT REGEX ARGS... [INPUT "yaml text"] [REJECT regex] [ENV VAR=value...])
function(explorb_cli_test name exit regex)
  cmake_parse_arguments(ARG "" "INPUT;REJECT" "ARGS;ENV" ${ARGN})
  list(JOIN ARG_ARGS "|" args)
  set(defs "-DCMD=$<TARGET_FILE:explorb>|${args}" -DEXPECT_EXIT=${exit} "-DEXPECT_OUTPUT=${regex}")
  if(DEFINED ARG_INPUT)
    list(APPEND defs -DINPUT_FILE=${SCRATCH}/${name}.yaml "-DINPUT_TEXT=${ARG_INPUT}")
  endif()
  if(DEFINED ARG_REJECT)
    list(APPEND defs "-DREJECT_OUTPUT=${ARG_REJECT}")
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${EXPECT})
  set_tests_properties(${name} PROPERTIES LABELS "integration" TIMEOUT 120)
  if(DEFINED ARG_ENV)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${ARG_ENV}")
  endif()
endfunction()

explorb_cli_test(explorb_help 0 "usage: explorb \\[--config FILE\\]" ARGS --help)
explorb_cli_test(explorb_version 0 "explorb ${PROJECT_VERSION}" ARGS --version)
explorb_cli_test(explorb_unknown_flag 2 "unknown argument \"--bogus\"" ARGS --bogus)
explorb_cli_test(explorb_missing_config 2 "/nonexistent.yaml: cannot open the configuration file"
                 ARGS --config /nonexistent.yaml)
explorb_cli_test(explorb_config_unknown_key 2
                 "unknown key 'realtime.lock_memroy'.*nothing was started"
                 ARGS --config ${SCRATCH}/explorb_config_unknown_key.yaml INPUT "realtime:\n  lock_memroy: true\n")
explorb_cli_test(explorb_config_wrong_type 2
                 "run.duration_s: expected a number in 0..86400 \\(s\\), got \"soon\""
                 ARGS --config ${SCRATCH}/explorb_config_wrong_type.yaml INPUT "run:\n  duration_s: soon\n")
explorb_cli_test(explorb_config_out_of_range 2
                 "realtime.prefault_heap_mib: expected an integer in 0..4096 \\(MiB\\), got \"99999\""
                 ARGS --config ${SCRATCH}/explorb_config_out_of_range.yaml INPUT "realtime:\n  prefault_heap_mib: 99999\n")
# Keys YAML allows but a configuration cannot mean (a list as a key, a key given twice) and a
# folder as --config: each names the entry and exits 2, nothing started (issue 22, item 2).
explorb_cli_test(explorb_config_list_key 2 "the top level: expected a key name, got a list at line 1.*nothing was started"
                 ARGS --config ${SCRATCH}/explorb_config_list_key.yaml INPUT "? [a]\n: 1\n")
explorb_cli_test(explorb_config_key_twice 2 "run.duration_s: given twice \\(lines 2 and 3\\)"
                 ARGS --config ${SCRATCH}/explorb_config_key_twice.yaml INPUT "run:\n  duration_s: 1\n  duration_s: 2\n")
explorb_cli_test(explorb_config_folder 2 "config: is a folder, not a configuration file"
                 ARGS --config ${PROJECT_SOURCE_DIR}/firmware_app/config)
# Start-up says which interfaces and peers DDS ended up with (Cyclone's own trace); the self-check
# warns, without failing, when CYCLONEDDS_URI opens DDS beyond loopback (issue 22, item 10).
explorb_cli_test(explorb_self_check 0
                 "DDS participant on domain 0: embedded localhost-only configuration; interfaces lo \\(127.0.0.1\\); peers 127.0.0.1; no multicast.*self-check: PASS"
                 ARGS --config ${PROJECT_SOURCE_DIR}/firmware_app/config/explorb.yaml --self-check --duration 1.5
                 REJECT "\\[warn\\]")
explorb_cli_test(explorb_self_check_warns_off_loopback 0
                 "peers 127.0.0.1, 192.0.2.7.*\\[warn\\] DDS is not loopback-only.*self-check: PASS"
                 ARGS --config ${PROJECT_SOURCE_DIR}/firmware_app/config/explorb.yaml --self-check --duration 1.5
                 ENV "CYCLONEDDS_URI=<Discovery><Peers><Peer address=\"192.0.2.7\"/></Peers></Discovery>")
add_subdirectory(dds)
add_subdirectory(gs)
add_subdirectory(sim)
add_subdirectory(can)
add_subdirectory(slam)
add_subdirectory(graph)
add_subdirectory(report)
# A run killed with SIGKILL keeps its run folder's last checkpoint (issue 22, item 11).
add_test(NAME explorb_killed_run_keeps_its_checkpoint
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run/killed_run.sh $<TARGET_FILE:explorb> ${SCRATCH})
set_tests_properties(explorb_killed_run_keeps_its_checkpoint PROPERTIES LABELS integration TIMEOUT 60)
# Live: processes on timers with rates or delays asserted; each runs alone under `ctest -j2`.
set_tests_properties(explorb_self_check explorb_self_check_warns_off_loopback explorb_killed_run_keeps_its_checkpoint
                     PROPERTIES PROCESSORS 2)
