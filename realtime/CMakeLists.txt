# realtime/: the real-time core. Plain libraries, one target per component; see README.md.

# Lock-free queues and the object pool (header-only).
add_library(explorb_rt_queues INTERFACE)
target_include_directories(explorb_rt_queues INTERFACE ${PROJECT_SOURCE_DIR})

add_library(explorb_rt_time STATIC time/Clock.cpp)
target_include_directories(explorb_rt_time PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_rt_time PRIVATE explorb_warnings)

add_library(explorb_rt_budget STATIC budget/TaskStats.cpp budget/StallWitness.cpp)
target_link_libraries(explorb_rt_budget PUBLIC explorb_rt_time PRIVATE explorb_warnings)

add_library(explorb_rt_startup STATIC startup/Startup.cpp)
target_include_directories(explorb_rt_startup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_rt_startup PUBLIC Threads::Threads PRIVATE explorb_warnings)

add_library(explorb_rt_sched STATIC sched/WakeEvent.cpp sched/WorkQueue.cpp sched/Scheduler.cpp)
target_link_libraries(explorb_rt_sched
  PUBLIC explorb_rt_time explorb_rt_budget explorb_rt_startup Threads::Threads
  PRIVATE explorb_warnings)
