# Getting the base to a goal: A* on the grids, the path tracker, and the recovery when tracking is
# lost (which drives through navigation::GoalDriver, an interface the mission implements).
add_library(explorb_navigation STATIC GridPlanner.cpp PathTracker.cpp Recovery.cpp)
target_include_directories(explorb_navigation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_navigation PUBLIC explorb_mapping PRIVATE explorb_warnings)
