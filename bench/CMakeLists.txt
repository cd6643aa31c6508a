# egress_bench: derivative-evaluation, whole-run and optimiser timings (Google Benchmark). See README.md.
find_package(benchmark REQUIRED)

add_executable(egress_bench bench_derivative.cpp bench_run.cpp bench_grid.cpp bench_optimize.cpp
                            bench_settle.cpp)
target_link_libraries(egress_bench PRIVATE egress_opt egress_study egress_io benchmark::benchmark)
# The benchmarks load studies/run.json from the source tree, wherever they are run from.
target_compile_definitions(egress_bench PRIVATE EGRESS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
