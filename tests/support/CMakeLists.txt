# Test helpers. The allocation counter replaces global operator new/delete: link it only into
# test executables. It is an OBJECT library so the replacement operators are always linked in.
add_library(explorb_test_alloc_counter OBJECT AllocCounter.cpp)
target_include_directories(explorb_test_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_test_alloc_counter PRIVATE explorb_warnings)
