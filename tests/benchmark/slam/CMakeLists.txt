# explorb-bench-slam: the SLAM front end's budgets (issue 6) on a TUM RGB-D folder, on one core:
# tracking per frame (ORB + Frame, Tracker::track), local BA per keyframe, cv::ORB as the peer of
# the ORB part, memory after N keyframes, heap allocations per frame after warm-up (the counter of
# tests/support). A timed tool; builds build/bin/explorb-bench-slam.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs features2d)
add_executable(explorb-bench-slam SlamBench.cpp SlamBenchMemory.cpp $<TARGET_OBJECTS:explorb_test_alloc_counter>)
target_include_directories(explorb-bench-slam PRIVATE ${PROJECT_SOURCE_DIR})
# The folder holding rgbd/ (as the SLAM tests: the source tree's ../shared/data), unless $EXPLORB_DATA_DIR.
target_compile_definitions(explorb-bench-slam PRIVATE EXPLORB_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(explorb-bench-slam PRIVATE
  explorb_slam_tracking explorb_formats opencv_imgcodecs opencv_features2d explorb_warnings)

# Smoke run (labelled "benchmark", so the release test preset skips it): the first 40 frames of
# 7scenes-50 and a 100-keyframe map; skipped when the data is missing, fails only if the program
# cannot run (exit 1: unreadable data).
add_test(NAME bench_slam_smoke COMMAND explorb-bench-slam --frames 40 --keyframes 100)
set_tests_properties(bench_slam_smoke PROPERTIES LABELS benchmark TIMEOUT 120 SKIP_REGULAR_EXPRESSION "no dataset at")
