# Micro-benchmarks (Google Benchmark, Debian's libbenchmark-dev). Not tests: no timing is
# asserted anywhere; figures go to bench/RESULTS.md.
add_executable(lfr_platform_bench platform_bench.cpp)
target_link_libraries(lfr_platform_bench PRIVATE lfr::platform benchmark::benchmark)
lfr_target_warnings(lfr_platform_bench RELAXED)

add_executable(lfr_lf_bench lf_bench.cpp)
target_link_libraries(lfr_lf_bench PRIVATE lfr::lf_offline benchmark::benchmark)
lfr_target_warnings(lfr_lf_bench RELAXED)

add_executable(lfr_recog_bench recog_match_bench.cpp)
target_link_libraries(lfr_recog_bench PRIVATE lfr::recog benchmark::benchmark)
lfr_target_warnings(lfr_recog_bench RELAXED)

add_executable(lfr_hal_bench hal_tof_bench.cpp)
target_link_libraries(lfr_hal_bench PRIVATE lfr::hal_sim benchmark::benchmark)
lfr_target_warnings(lfr_hal_bench RELAXED)
