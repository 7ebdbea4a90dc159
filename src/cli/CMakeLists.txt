# SPDX-License-Identifier: GPL-3.0-or-later
add_library(trackwave_cli STATIC common.cpp cmd_ingest.cpp cmd_batch.cpp cmd_merge.cpp cmd_tune_fft.cpp analysis_options.cpp cmd_signal.cpp cmd_analyze.cpp cmd_vtsdm.cpp cmd_thresholds.cpp vtsdm_options.cpp
  cmd_align.cpp cmd_trend.cpp cmd_report.cpp cmd_sections.cpp)
target_link_libraries(trackwave_cli PUBLIC trackwave::app trackwave::params Boost::program_options)
add_executable(trackwave main.cpp)
target_link_libraries(trackwave PRIVATE trackwave_cli)
set_target_properties(trackwave PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
