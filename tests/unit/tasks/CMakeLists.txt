# Thread-free unit tests of the tasks (issue 21): one file per task of firmware_app/tasks/, each
# driving its task through its inputs run by run and checking its outputs, as MotorControlTest
# does (F Prime's component tests). Grouped into two executables to keep link time down.
explorb_unit_test(unit_tasks_nav
                  SOURCES HeartbeatTaskTest.cpp SensorInputTaskTest.cpp HealthTaskTest.cpp NavigationTaskTest.cpp
                  LIBS explorb_tasks explorb_sim_drives explorb_can_transport)
explorb_unit_test(unit_tasks_slam
                  SOURCES CameraInputTaskTest.cpp MapSnapshotTaskTest.cpp LocalMappingTaskTest.cpp LoopClosingTaskTest.cpp
                  TrackingTaskTest.cpp
                  LIBS explorb_tasks explorb_sim_drives explorb_can_transport)
explorb_unit_test(unit_tasks_telemetry
                  SOURCES GraphTaskTest.cpp TelemetryTaskTest.cpp
                  LIBS explorb_tasks explorb_sim_drives explorb_can_transport)
# Tracking 640x480 frames is slow in the sanitizer builds (ThreadSanitizer: tracking's test about
# 150 s, navigation's rig about 70 s): as unit_slam_odometry, a longer limit.
set_tests_properties(unit_tasks_nav unit_tasks_slam unit_tasks_telemetry PROPERTIES TIMEOUT 400)
