# SPDX-License-Identifier: GPL-3.0-or-later
# trackwave_module(NAME SOURCES... DEPS ...): one library per module, aliased trackwave::NAME.
# The dependency list is the layering rule (docs/architecture.md): a module may link only the
# modules below it.
function(trackwave_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(trackwave_${name} STATIC ${ARG_SOURCES})
  add_library(trackwave::${name} ALIAS trackwave_${name})
  target_include_directories(trackwave_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(trackwave_${name} PUBLIC ${ARG_DEPS})
  # Kept for the layering test (cmake/CheckLayering.cmake): the trackwave modules it links.
  set(module_deps "")
  foreach(dep ${ARG_DEPS})
    if(dep MATCHES "^trackwave::(.+)$")
      list(APPEND module_deps ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY TRACKWAVE_MODULES ${name})
  set_property(GLOBAL PROPERTY TRACKWAVE_MODULE_DEPS_${name} "${module_deps}")
endfunction()

# trackwave_layering_rules(FILE): writes, for each module, the modules it may include (itself and
# all it links, directly or through another module) as `set(allowed_NAME ...)` lines, and the
# modules it links directly (its DEPS) as `set(deps_NAME ...)` lines.
function(trackwave_layering_rules file)
  get_property(modules GLOBAL PROPERTY TRACKWAVE_MODULES)
  set(text "set(modules ${modules})\n")
  foreach(m ${modules})
    set(allowed ${m})
    set(frontier ${m})
    while(frontier)
      list(POP_FRONT frontier current)
      get_property(deps GLOBAL PROPERTY TRACKWAVE_MODULE_DEPS_${current})
      foreach(d ${deps})
        if(NOT d IN_LIST allowed)
          list(APPEND allowed ${d})
          list(APPEND frontier ${d})
        endif()
      endforeach()
    endwhile()
    get_property(direct GLOBAL PROPERTY TRACKWAVE_MODULE_DEPS_${m})
    string(APPEND text "set(allowed_${m} ${allowed})\nset(deps_${m} ${direct})\n")
  endforeach()
  file(WRITE ${file} "${text}")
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
