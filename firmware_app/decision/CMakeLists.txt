# The D-optimality of graphs (SPEC section 5): the number of weighted spanning trees, BaseGraph for
# scoring many candidate branches on one factorised base; explorb-dopt. The decision of issue 13
# (hallucinated graphs, the choice among frontiers) lands here.
add_library(explorb_decision STATIC DOptimality.cpp)
target_include_directories(explorb_decision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_decision PUBLIC explorb_slam_ba PRIVATE explorb_warnings)
add_subdirectory(tools)
