# trackwave_module(NAME SOURCES... DEPS ...): one library per module, aliased trackwave::NAME.
# The dependency list is the layering rule (docs/architecture.md): a module may link only the
# modules below it.
function(trackwave_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(trackwave_${name} STATIC ${ARG_SOURCES})
  add_library(trackwave::${name} ALIAS trackwave_${name})
  target_include_directories(trackwave_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(trackwave_${name} PUBLIC ${ARG_DEPS})
endfunction()

# trackwave_test(NAME SOURCES... LIBS ...): one GoogleTest executable registered with CTest.
function(trackwave_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TRACKWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRACKWAVE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # TRACKWAVE_FFT_WISDOM empty: no machine's FFTW wisdom (`trackwave tune-fft`) in the tests,
  # whose transforms then round the same on every machine.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TRACKWAVE_FFT_WISDOM=")
endfunction()
