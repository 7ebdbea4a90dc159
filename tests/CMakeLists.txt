# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)

trackwave_test(core_test SOURCES core/channel_test.cpp core/date_test.cpp core/numbers_test.cpp core/paths_test.cpp
  core/pool_test.cpp core/shared_loop_test.cpp core/threads_test.cpp LIBS trackwave::core)
trackwave_test(io_test SOURCES io/reader_test.cpp io/profile_test.cpp io/plausibility_test.cpp io/cit_test.cpp io/uk_ascii_test.cpp io/coordinates_test.cpp LIBS trackwave::io)
trackwave_test(dsp_test
  SOURCES dsp/masked_test.cpp dsp/fft_test.cpp dsp/welch_test.cpp dsp/bandpass_test.cpp dsp/spectra_test.cpp
          dsp/generator_test.cpp dsp/chord_test.cpp dsp/content_test.cpp dsp/periodic_test.cpp
  LIBS trackwave::dsp)
trackwave_test(scoring_test SOURCES scoring/analysis_test.cpp scoring/tables_test.cpp scoring/resolution_test.cpp scoring/edge_test.cpp scoring/content_test.cpp scoring/sections_test.cpp scoring/parameters_test.cpp scoring/exceedances_test.cpp scoring/periodic_test.cpp scoring/quality_test.cpp LIBS trackwave::scoring)
trackwave_test(compare_test SOURCES compare/alignment_test.cpp compare/trend_test.cpp compare/difference_test.cpp LIBS trackwave::compare trackwave::io)
trackwave_test(store_test SOURCES store/database_test.cpp store/schema_test.cpp store/sample_codec_test.cpp store/section_status_column_test.cpp store/quality_test.cpp LIBS trackwave::store SQLiteCpp)
target_include_directories(store_test PRIVATE ${PROJECT_SOURCE_DIR}/src/store)  # schema.hpp, private to the store
trackwave_test(app_test SOURCES app/app_test.cpp app/batch_test.cpp app/merge_test.cpp app/model_thresholds_test.cpp app/plan_targets_test.cpp app/workorders_test.cpp LIBS trackwave::app)
# Input plausibility: resolvable range, units, spikes, dates, profile recognition.
trackwave_test(ingest_plausibility_test SOURCES app/ingest_plausibility_test.cpp LIBS trackwave::app nlohmann_json::nlohmann_json)
add_dependencies(ingest_plausibility_test trackwave)
target_compile_definitions(ingest_plausibility_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
trackwave_test(cli_test SOURCES cli/cli_test.cpp LIBS trackwave::store)
add_dependencies(cli_test trackwave)
target_compile_definitions(cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
trackwave_test(compare_cli_test SOURCES cli/compare_cli_test.cpp LIBS trackwave::dsp nlohmann_json::nlohmann_json fmt::fmt)
trackwave_test(mapping_cli_test SOURCES cli/mapping_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(mapping_cli_test trackwave)
target_compile_definitions(mapping_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
add_dependencies(compare_cli_test trackwave)
target_compile_definitions(compare_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# Hardening (issue 10): exit statuses, the bad-input corpus, crash safety.
trackwave_test(hardening_test SOURCES cli/exit_status_test.cpp cli/corpus_test.cpp cli/crash_test.cpp
  LIBS trackwave::store SQLiteCpp OpenSSL::Crypto nlohmann_json::nlohmann_json)
add_dependencies(hardening_test trackwave)
target_compile_definitions(hardening_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")

add_test(NAME filter_response_matches_scipy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/filter_response_vs_scipy.py $<TARGET_FILE:trackwave>
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})

# The report's parts from hand-made inputs (plot layout, number formats, sections, strip, rails).
trackwave_test(report_test SOURCES report/report_test.cpp report/html_parts_test.cpp report/plan_part_test.cpp LIBS trackwave::report)
target_include_directories(report_test PRIVATE ${PROJECT_SOURCE_DIR}/src/report)  # svg.hpp, sections.hpp, html_parts.hpp: private
# The HTML report in Debian's chromium, headless (tools/setup.sh installs it).
add_test(NAME report_in_browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.py $<TARGET_FILE:trackwave> ${PROJECT_SOURCE_DIR})

# Oracles in Python (Debian's numpy/scipy, installed by tools/setup.sh), run on trackwave's output.
add_test(NAME psd_matches_scipy_welch
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/psd_vs_scipy.py $<TARGET_FILE:trackwave>
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})

trackwave_test(vtsdm_test SOURCES vtsdm/newmark_test.cpp vtsdm/vehicle_test.cpp vtsdm/track_test.cpp vtsdm/creep_test.cpp vtsdm/thresholds_test.cpp vtsdm/modal_labels_test.cpp vtsdm/ballasted_track_test.cpp vtsdm/sway_test.cpp vtsdm/sine_entry_test.cpp vtsdm/run_status_test.cpp LIBS trackwave::params)
trackwave_test(params_test SOURCES params/parameter_files_test.cpp LIBS trackwave::params)

trackwave_test(response_test SOURCES response/engines_test.cpp response/frf_engine_test.cpp response/flexible_unloading_test.cpp response/wheel_lift_test.cpp LIBS trackwave::response trackwave::params trackwave::io)
target_include_directories(response_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vtsdm)
# Measured input, comfort and section scoring (issue 7 sections 1 and 3).
trackwave_test(response_scoring_test SOURCES response/simulate_input_test.cpp response/comfort_test.cpp response/scoring_test.cpp response/wheel_band_test.cpp response/section_status_test.cpp response/linear_validity_test.cpp LIBS trackwave::response trackwave::params trackwave::io)
trackwave_test(simulate_cli_test SOURCES cli/simulate_cli_test.cpp LIBS nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(simulate_cli_test trackwave)
target_compile_definitions(simulate_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
trackwave_test(batch_cli_test SOURCES cli/batch_cli_test.cpp LIBS trackwave::app SQLiteCpp)
add_dependencies(batch_cli_test trackwave)
target_compile_definitions(batch_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# A hostile inbox, aliased paths, inputs that are not regular files, speeds out of range.
trackwave_test(hostile_input_test SOURCES cli/hostile_input_test.cpp LIBS trackwave::app SQLiteCpp nlohmann_json::nlohmann_json)
add_dependencies(hostile_input_test trackwave)
target_compile_definitions(hostile_input_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# Its own binary: it replaces the global operator new to count allocations per step.
trackwave_test(stepper_allocation_test SOURCES vtsdm/stepper_allocation_test.cpp LIBS trackwave::params)
target_include_directories(stepper_allocation_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vtsdm ${PROJECT_SOURCE_DIR}/src/vtsdm)

# As in trackwave_test: no machine's FFTW wisdom in the tests.
set_tests_properties(filter_response_matches_scipy report_in_browser psd_matches_scipy_welch
  PROPERTIES ENVIRONMENT "TRACKWAVE_FFT_WISDOM=")

# The layering rule (docs/architecture.md) on the real tree, and on a tree that breaks it (dsp
# including store), which the check must refuse.
trackwave_layering_rules(${PROJECT_BINARY_DIR}/layering_rules.cmake)
add_test(NAME Layering.IncludesFollowTheModuleDependencies
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DRULES=${PROJECT_BINARY_DIR}/layering_rules.cmake
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
add_test(NAME Layering.AnIncludeAgainstTheLayersIsRefused
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/data/layering
          -DRULES=${PROJECT_BINARY_DIR}/layering_rules.cmake -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
set_tests_properties(Layering.AnIncludeAgainstTheLayersIsRefused PROPERTIES
  PASS_REGULAR_EXPRESSION "src/dsp/bad.cpp: module dsp includes trackwave/store/")
# docs/architecture.md's module table and layer order against the DEPS of src/CMakeLists.txt; and
# a doc that gets one dependency wrong (tests/data/layering/architecture_wrong.md), refused.
add_test(NAME Layering.TheArchitectureDocMatchesTheModuleDependencies
  COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md -DRULES=${PROJECT_BINARY_DIR}/layering_rules.cmake
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckArchitectureDoc.cmake)
add_test(NAME Layering.AnArchitectureDocThatDisagreesIsRefused
  COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/tests/data/layering/architecture_wrong.md
          -DRULES=${PROJECT_BINARY_DIR}/layering_rules.cmake -P ${PROJECT_SOURCE_DIR}/cmake/CheckArchitectureDoc.cmake)
set_tests_properties(Layering.AnArchitectureDocThatDisagreesIsRefused PROPERTIES
  PASS_REGULAR_EXPRESSION "module io: the table says it links \\[core, dsp\\], CMake's DEPS say \\[core\\].*layer order: params comes before vtsdm")
# No function in src/ longer than 80 lines from brace to brace (tools/long_functions.py lists
# them); and the checker, on a file made for it, finds each long function and no short one.
add_test(NAME Shape.NoFunctionInSrcIsLongerThan80Lines
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/long_functions.py ${PROJECT_SOURCE_DIR}/src)
add_test(NAME Shape.TheLongFunctionCheckerFindsEachLongFunction
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/long_functions.py ${CMAKE_CURRENT_SOURCE_DIR}/data/long_functions)
set_tests_properties(Shape.TheLongFunctionCheckerFindsEachLongFunction PROPERTIES
  PASS_REGULAR_EXPRESSION "^tests/data/long_functions/sample.cpp:447: LongTemplate \\(90 lines\\)\ntests/data/long_functions/sample.cpp:173: LongInline \\(84 lines\\)\ntests/data/long_functions/sample.cpp:260: Widget::Widget \\(82 lines\\)\ntests/data/long_functions/sample.cpp:8: LongPlain \\(81 lines\\)\n$"
  FAIL_REGULAR_EXPRESSION "Short")
# The sample data generator reproduces sample_data/ byte for byte; its usage errors exit 2.
add_test(NAME SampleData.TheGeneratorWritesTheBundledFilesAndRefusesBadArguments
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/sample_data_test.py $<TARGET_FILE:make_sample_data> ${PROJECT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
# Output plausibility: what analyze, sections and report say about a run.
trackwave_test(output_plausibility_test SOURCES cli/output_plausibility_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(output_plausibility_test trackwave)
target_compile_definitions(output_plausibility_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# What the commands say about their input: batch per file, profile recognition, resolution.
trackwave_test(input_messages_test SOURCES cli/input_messages_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(input_messages_test trackwave)
target_compile_definitions(input_messages_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
trackwave_test(near_edge_test SOURCES cli/near_edge_test.cpp cli/content_cli_test.cpp
  LIBS trackwave::dsp nlohmann_json::nlohmann_json SQLiteCpp SQLite::SQLite3)
add_dependencies(near_edge_test trackwave)
target_compile_definitions(near_edge_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# Trends a track engineer can trust: maintenance steps, sensitive bands, bridged input.
trackwave_test(trend_cli_test SOURCES cli/trend_cli_test.cpp LIBS trackwave::app nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(trend_cli_test trackwave)
target_compile_definitions(trend_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# The threshold row each section is scored against, as the commands say it.
trackwave_test(threshold_rows_test SOURCES cli/threshold_rows_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(threshold_rows_test trackwave)
target_compile_definitions(threshold_rows_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# The query commands and opening a database.
trackwave_test(query_commands_test SOURCES cli/query_commands_test.cpp LIBS SQLiteCpp SQLite::SQLite3)
add_dependencies(query_commands_test trackwave)
target_compile_definitions(query_commands_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# Absent means absent: a run without alignment has no lateral value anywhere.
trackwave_test(absent_channel_test SOURCES cli/absent_channel_test.cpp LIBS nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(absent_channel_test trackwave)
target_compile_definitions(absent_channel_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
# The vehicle-track commands: their use cases (app/simulate, app/thresholds, app/model_response)
# and their option parsing, without the command line's files.
trackwave_test(vtsdm_app_test SOURCES app/simulate_test.cpp app/thresholds_test.cpp LIBS trackwave::app)
trackwave_test(vtsdm_parse_test SOURCES cli/vtsdm_parse_test.cpp LIBS trackwave_cli)

# The command line's presentation layer (src/cli/present/): CSV quoting, tables, --format.
trackwave_test(cli_present_test SOURCES cli/present_test.cpp LIBS trackwave_cli)
# The commands' ParseX on their own: no binary, no database.
trackwave_test(cli_parse_test SOURCES cli/parse_test.cpp LIBS trackwave_cli)
trackwave_test(thresholds_cli_test SOURCES cli/thresholds_cli_test.cpp)
add_dependencies(thresholds_cli_test trackwave)
target_compile_definitions(thresholds_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")

# Fastener-adjustment plans on generated track, the optimum checked by SciPy (tests/plan/linprog_oracle.py).
trackwave_test(plan_test SOURCES plan/plan_test.cpp LIBS trackwave::plan nlohmann_json::nlohmann_json)
target_compile_definitions(plan_test PRIVATE TRACKWAVE_ORACLE="${CMAKE_CURRENT_SOURCE_DIR}/plan/linprog_oracle.py")
# `plan` end to end: bad input, the planned run of --as-run through analyze, sections, runs and report.
trackwave_test(plan_cli_test SOURCES cli/plan_cli_test.cpp LIBS SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(plan_cli_test trackwave)
target_compile_definitions(plan_cli_test PRIVATE TRACKWAVE_EXE="$<TARGET_FILE:trackwave>")
