# The layers from the sources (issue 21): no forbidden include arrow, and the check itself catches
# each kind of arrow it forbids. Label "structure": no build needed, part of the release run.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME structure_layers COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_layers_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layers.py --self-test)
set_tests_properties(structure_layers structure_layers_self_test PROPERTIES LABELS "structure" TIMEOUT 60)
add_test(NAME structure_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format.sh ${PROJECT_SOURCE_DIR})
add_test(NAME structure_format_self_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format.sh --self-test)
set_tests_properties(structure_format structure_format_self_test PROPERTIES LABELS "structure" TIMEOUT 120)
# ThreadSanitizer runs the unit tests marked THREADS: each test that starts a thread is marked.
add_test(NAME structure_threads COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/threads.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_threads_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/threads.py --self-test)
set_tests_properties(structure_threads structure_threads_self_test PROPERTIES LABELS "structure" TIMEOUT 60)
