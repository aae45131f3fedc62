find_package(benchmark REQUIRED)
# Micro-benchmarks (Google Benchmark): ΔH per term, connectivity test, one MCS.
add_executable(cellmatrix_micro_bench micro_bench.cpp)
target_link_libraries(cellmatrix_micro_bench PRIVATE cellmatrix::cellmatrix cellmatrix_substrate cellmatrix_fields
                                             benchmark::benchmark)
target_compile_definitions(cellmatrix_micro_bench PRIVATE CELLMATRIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Whole-scenario benchmarks: median of repeated timed runs, printed as `bench:` lines.
add_executable(cellmatrix_scenario_bench scenario_bench.cpp)
target_link_libraries(cellmatrix_scenario_bench PRIVATE cellmatrix::cellmatrix)
target_compile_definitions(cellmatrix_scenario_bench PRIVATE
                           CELLMATRIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
