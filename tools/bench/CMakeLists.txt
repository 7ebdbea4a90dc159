# SPDX-License-Identifier: GPL-3.0-or-later
# Speed is measured here, never in tests. Build with -DTRACKWAVE_BENCHMARKS=ON (tools/bench/run.sh does).
find_package(benchmark REQUIRED)
add_executable(pipeline_benchmark pipeline_benchmark.cpp)
target_link_libraries(pipeline_benchmark PRIVATE trackwave::scoring benchmark::benchmark)
add_executable(pipeline_once pipeline_once.cpp)
target_link_libraries(pipeline_once PRIVATE trackwave::scoring)
add_executable(vtsdm_benchmark vtsdm_benchmark.cpp)
target_link_libraries(vtsdm_benchmark PRIVATE trackwave::params benchmark::benchmark)
target_compile_definitions(vtsdm_benchmark PRIVATE TRACKWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(frf_benchmark frf_benchmark.cpp)
target_link_libraries(frf_benchmark PRIVATE trackwave::response trackwave::params benchmark::benchmark)
target_include_directories(frf_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/response)
target_compile_definitions(frf_benchmark PRIVATE TRACKWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The time engine's real-time factor and one threshold row (issue 7 section 4, issue 11).
add_executable(time_engine_benchmark time_engine_benchmark.cpp)
target_link_libraries(time_engine_benchmark PRIVATE trackwave::params trackwave::dsp benchmark::benchmark)
target_compile_definitions(time_engine_benchmark PRIVATE TRACKWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The batch's single writer: sample-blob encoding and storing an analysis (issue 9).
add_executable(store_benchmark store_benchmark.cpp)
target_link_libraries(store_benchmark PRIVATE trackwave::store trackwave::scoring benchmark::benchmark)
