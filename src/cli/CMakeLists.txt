# The presentation layer (present/): CSV, tables, JSON and --format, used by every command.
add_library(trackwave_cli_present STATIC present/csv.cpp present/numbers.cpp present/table.cpp present/json.cpp
  present/format.cpp)
target_include_directories(trackwave_cli_present PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trackwave_cli_present PUBLIC fmt::fmt nlohmann_json::nlohmann_json Boost::program_options)

add_library(trackwave_cli STATIC common.cpp cmd_ingest.cpp cmd_batch.cpp cmd_merge.cpp cmd_tune_fft.cpp analysis_options.cpp cmd_signal.cpp cmd_analyze.cpp cmd_vtsdm.cpp cmd_simulate.cpp simulate_present.cpp cmd_thresholds.cpp thresholds_present.cpp vtsdm_options.cpp
  cmd_align.cpp cmd_trend.cpp cmd_report.cpp cmd_sections.cpp)
target_link_libraries(trackwave_cli PUBLIC trackwave_cli_present trackwave::app trackwave::params Boost::program_options)
add_executable(trackwave main.cpp)
target_link_libraries(trackwave PRIVATE trackwave_cli)
set_target_properties(trackwave PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
