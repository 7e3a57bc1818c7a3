# explorb-slam-offline's command line (label "integration").
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
set(OFFLINE $<TARGET_FILE:explorb-slam-offline>)
set(SEVEN ${PROJECT_SOURCE_DIR}/../shared/data/rgbd/7scenes-50)
add_test(NAME slam_ate_of_the_reference_is_zero COMMAND ${CMAKE_COMMAND}
         "-DCMD=${OFFLINE}|--ate|${SEVEN}/groundtruth.txt|--traj|${SEVEN}/groundtruth.txt"
         -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=ATE over 50 pose pairs: RMSE 0.0000 m" -P ${EXPECT})
set_tests_properties(slam_ate_of_the_reference_is_zero PROPERTIES SKIP_REGULAR_EXPRESSION "cannot open")
add_test(NAME slam_ate_bad_file COMMAND ${CMAKE_COMMAND}
         "-DCMD=${OFFLINE}|--ate|${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt|--traj|${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt"
         -DEXPECT_EXIT=1 "-DEXPECT_OUTPUT=CMakeLists.txt:[0-9]+: expected \"timestamp tx ty tz qx qy qz qw\"" -P ${EXPECT})
add_test(NAME slam_offline_usage COMMAND ${CMAKE_COMMAND} "-DCMD=${OFFLINE}|--traj" -DEXPECT_EXIT=2
         "-DEXPECT_OUTPUT=bad or incomplete argument '--traj'" -P ${EXPECT})
set_tests_properties(slam_ate_of_the_reference_is_zero slam_ate_bad_file slam_offline_usage PROPERTIES LABELS integration TIMEOUT 60)
# The robot's slam.orb.* reach the offline tool through --config (issue 21: one entry, every user).
set(ORB_CONFIG ${CMAKE_CURRENT_BINARY_DIR}/orb500.yaml)
file(WRITE ${ORB_CONFIG} "slam: {orb: {features: 500, scale_factor: 1.5}}\n")
add_test(NAME slam_offline_reads_the_robots_orb_settings COMMAND ${CMAKE_COMMAND}
         "-DCMD=${OFFLINE}|--tum|${SEVEN}|--out|${CMAKE_CURRENT_BINARY_DIR}/orb500.tum|--vocabulary|none|--config|${ORB_CONFIG}"
         -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=orb: features 500, scale factor 1.5" -P ${EXPECT})
set_tests_properties(slam_offline_reads_the_robots_orb_settings PROPERTIES LABELS integration TIMEOUT 120
                     SKIP_REGULAR_EXPRESSION "no such folder|cannot open|No such file")

# Accuracy: the real Kinect frames of 7-Scenes (issue 6: ATE RMSE at most 2 cm, every frame tracked).
add_test(NAME slam_seven_scenes_ate COMMAND ${CMAKE_COMMAND} -DOFFLINE=${OFFLINE} -DDIR=${SEVEN}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/seven-scenes.tum -DMAX_RMSE=0.02 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_seven_scenes_ate PROPERTIES LABELS integration TIMEOUT 300 SKIP_REGULAR_EXPRESSION "no dataset at")
# No false loop on 7-Scenes (issue 7): its 6 keyframes are all checked for a loop (from the
# first on), none is closed.
add_test(NAME slam_seven_scenes_no_false_loop COMMAND ${CMAKE_COMMAND} -DOFFLINE=${OFFLINE} -DDIR=${SEVEN}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/seven-scenes-loops.tum -DMAX_RMSE=0.02 -DMAX_LOOPS=0 -DMIN_LOOP_QUERIES=4
         "-DOFFLINE_ARGS=--loop-after|1"
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_seven_scenes_no_false_loop PROPERTIES LABELS integration TIMEOUT 300 SKIP_REGULAR_EXPRESSION "no dataset at")

# Accuracy on the house (issue 6: ATE RMSE at most 3 cm, never LOST): the first 60 s of the world's
# route, rendered by explorb-sim drive (about 70 s on 2 cores), then the SLAM (about 45 s).
add_test(NAME slam_house_route_ate COMMAND ${CMAKE_COMMAND} -DOFFLINE=${OFFLINE} -DSIM=$<TARGET_FILE:explorb-sim>
         "-DDRIVE_ARGS=--world|house|--path|${PROJECT_SOURCE_DIR}/../shared/data/worlds/small-house/routes/route.yaml|--duration|60"
         -DDIR=${CMAKE_CURRENT_BINARY_DIR}/house-60s -DOUT=${CMAKE_CURRENT_BINARY_DIR}/house-60s.tum -DMAX_RMSE=0.03
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_house_route_ate PROPERTIES LABELS integration TIMEOUT 900
                     SKIP_REGULAR_EXPRESSION "no AWS worlds under")

# Loop closing (issue 7): a loop around the house's kitchen island, back to the start after 85 s
# (rendered once, about 100 s on 2 cores, for the two tests below). The map drifts by about 0.6 m
# and 5 deg on the way (the turns), more than a pose-proximity search would bridge: the loop must
# be found by appearance, verified, corrected and followed by a global BA. The trajectory then
# stays about 12 cm off in those turns (the images there hardly tell it from the truth: see the
# README), so this test bounds the ATE at 15 cm; the 3 cm test is the one below.
set(LOOP_DIR ${CMAKE_CURRENT_BINARY_DIR}/house-loop)
add_test(NAME slam_render_house_loop COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:explorb-sim>
         "-DDRIVE_ARGS=--world|house|--path|${CMAKE_CURRENT_SOURCE_DIR}/house_loop.txt" -DDIR=${LOOP_DIR} -DRENDER_ONLY=1
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_render_house_loop PROPERTIES LABELS integration TIMEOUT 600 FIXTURES_SETUP house_loop
                     SKIP_REGULAR_EXPRESSION "no AWS worlds under")
# A blank wall for 3 s on the way (the camera's frames replaced from 30 to 33 s): LOST, then
# relocalised when the texture returns, the jump from the last tracked pose no faster than the
# robot can drive (0.2 m/s, with margin: 0.3); and the loop still closed at the end. Steps between
# tracked frames stay under 0.1 m (tracking's own jitter in the turns reaches 0.06 m per frame; a
# robot at 0.2 m/s moves 0.007 m). One SLAM run for both (issue 22: the test command in 25
# minutes); the loop without the blank wall is label "long" (toolchain/test.sh --all).
add_test(NAME slam_house_blank_wall_relocalises_and_the_loop_closes COMMAND ${CMAKE_COMMAND} -DOFFLINE=${OFFLINE}
         -DDIR=${LOOP_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/house-blank.tum "-DOFFLINE_ARGS=--blank|30|33" -DMAX_LOST=100
         -DMIN_RELOCALISATIONS=1 -DMAX_RELOCALISATION_SPEED=0.3 -DMAX_STEP=0.1 -DMAX_RMSE=0.15 -DMIN_LOOPS=1 -DMIN_DRIFT=0.3
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
add_test(NAME slam_house_loop_closes COMMAND ${CMAKE_COMMAND} -DOFFLINE=${OFFLINE} -DDIR=${LOOP_DIR}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/house-loop.tum -DMAX_RMSE=0.15 -DMIN_LOOPS=1 -DMIN_DRIFT=0.3
         -DMAX_STEP=0.1 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_house_blank_wall_relocalises_and_the_loop_closes PROPERTIES LABELS integration TIMEOUT 600
                     FIXTURES_REQUIRED house_loop SKIP_REGULAR_EXPRESSION "no dataset at")
set_tests_properties(slam_house_loop_closes PROPERTIES LABELS long TIMEOUT 600
                     FIXTURES_REQUIRED house_loop SKIP_REGULAR_EXPRESSION "no dataset at")

# Loop-closing accuracy: the same loop counter-clockwise (tracking alone drifts only 5 cm there),
# with the drift injected by a depth blackout from 20 to 52 s (the Kinect's depth lost, as in
# sunlight, for a turn and two straights): tracking goes on without depth and the map drifts about
# 0.3 m. The loop must be found by appearance and the trajectory end within 3 cm RMSE. (The map
# starts on the third frame.)
set(LOOP_CCW_DIR ${CMAKE_CURRENT_BINARY_DIR}/house-loop-ccw)
add_test(NAME slam_render_house_loop_ccw COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:explorb-sim>
         "-DDRIVE_ARGS=--world|house|--pose|0|0|3.14159|--path|${CMAKE_CURRENT_SOURCE_DIR}/house_loop_ccw.txt" -DDIR=${LOOP_CCW_DIR}
         -DRENDER_ONLY=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_render_house_loop_ccw PROPERTIES LABELS integration TIMEOUT 600 FIXTURES_SETUP house_loop_ccw
                     SKIP_REGULAR_EXPRESSION "no AWS worlds under")
add_test(NAME slam_house_depth_blackout_loop_within_3cm COMMAND ${CMAKE_COMMAND} -DOFFLINE=${OFFLINE} -DDIR=${LOOP_CCW_DIR}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/house-loop-ccw.tum "-DOFFLINE_ARGS=--no-depth|20|52" -DMAX_LOST=5 -DMAX_RMSE=0.03 -DMIN_LOOPS=1
         -DMIN_DRIFT=0.2 -DMAX_STEP=0.1 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake)
set_tests_properties(slam_house_depth_blackout_loop_within_3cm PROPERTIES LABELS integration TIMEOUT 600
                     FIXTURES_REQUIRED house_loop_ccw SKIP_REGULAR_EXPRESSION "no dataset at")

# Live: explorb's tracking and local_mapping tasks on explorb-sim's camera over DDS (domain 132),
# the simulated base scripted along the house route; every frame tracked, keyframes mapped.
set(SLAM_CONFIG ${CMAKE_CURRENT_BINARY_DIR}/explorb-slam.yaml)
file(WRITE ${SLAM_CONFIG} "dds: {domain_id: 132}\nslam: {enabled: true}\n")
add_test(NAME slam_live_explorb_on_explorb_sim
         COMMAND ${PROJECT_SOURCE_DIR}/tests/integration/dds/run_pair.sh --
                 $<TARGET_FILE:explorb-sim> run --world house --domain 132 --rtf 0.5 --duration 300 --ready @READY@
                 --path ${PROJECT_SOURCE_DIR}/../shared/data/worlds/small-house/routes/route.yaml --
                 ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:explorb>|--config|${SLAM_CONFIG}|--self-check|--duration|30"
                 -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=SLAM: [1-9][0-9][0-9]+ frames, [0-9]+ tracked, 0 lost, [0-9]+ before initialisation .* [1-9][0-9]* keyframes \\([1-9][0-9]* mapped, [0-9]+ BAs cut short\\).*place recognition: on; [0-9]+ relocalisations, [0-9]+ loops closed .*pose graph: [1-9][0-9]* extracted \\([1-9][0-9]* published\\), the last with [1-9][0-9]* keyframes, [1-9][0-9]* edges"
                 -P ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
set_tests_properties(slam_live_explorb_on_explorb_sim PROPERTIES LABELS integration TIMEOUT 150 PROCESSORS 2
                     SKIP_REGULAR_EXPRESSION "no AWS worlds under")  # live: alone under ctest -j2
# Bad input (issue 22, item 3): a focal length <= 0 is a usage error; a frame of another size than
# the first a clear error naming it.
add_test(NAME slam_offline_focal_length_positive COMMAND ${CMAKE_COMMAND}
         "-DCMD=${OFFLINE}|--tum|.|--fx|0|--fy|525|--cx|320|--cy|240" -DEXPECT_EXIT=2
         "-DEXPECT_OUTPUT=--fx expects a number > 0 \\(pixels\\)" -P ${EXPECT})
add_test(NAME slam_offline_frame_of_another_size
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/other_size.sh $<TARGET_FILE:explorb-sim> ${OFFLINE} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(slam_offline_focal_length_positive slam_offline_frame_of_another_size PROPERTIES LABELS integration TIMEOUT 120)
