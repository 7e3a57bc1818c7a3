# explorb-bench-dopt: the D-optimality budgets (issue 8) on pose graphs of 100, 1,000 and 10,000
# vertices, on one core: one evaluation (sparse logSpanningTrees) next to the reference's dense
# log-determinant (Eigen LLT and PartialPivLU), and candidate branches scored incrementally
# (BaseGraph) next to a full evaluation; graph_extraction on a synthetic map, the full rebuild next
# to the incremental extractor. A timed tool; builds build/bin/explorb-bench-dopt.
add_executable(explorb-bench-dopt DoptBench.cpp ExtractionBench.cpp)
target_include_directories(explorb-bench-dopt PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb-bench-dopt PRIVATE explorb_graph explorb_decision explorb_warnings)

# Smoke run (labelled "benchmark", so the release test preset skips it): 100 and 1,000 vertices,
# dense baseline included, extraction on 100 keyframes; fails only if a result disagrees (sparse vs
# dense, incremental vs full) or cannot be computed.
add_test(NAME bench_dopt_smoke COMMAND explorb-bench-dopt --max-vertices 1000 --keyframes 100)
set_tests_properties(bench_dopt_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
