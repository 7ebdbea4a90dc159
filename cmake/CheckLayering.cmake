# SPDX-License-Identifier: GPL-3.0-or-later
# cmake -DSOURCE_DIR=DIR -DRULES=FILE -P CheckLayering.cmake
# The layering of docs/architecture.md, checked: every `#include "trackwave/X/..."` in a module's
# sources (src/M) and headers (include/trackwave/M) names M itself or a module M links, directly
# or through another (the DEPS of trackwave_module in src/CMakeLists.txt, written to RULES at
# configure time). The build cannot refuse these itself: every module has the same include root.
cmake_minimum_required(VERSION 3.16)  # IN_LIST in script mode
include(${RULES})
set(violations "")
foreach(m ${modules})
  file(GLOB_RECURSE files "${SOURCE_DIR}/src/${m}/*.cpp" "${SOURCE_DIR}/src/${m}/*.hpp"
       "${SOURCE_DIR}/include/trackwave/${m}/*.hpp")
  foreach(f ${files})
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"trackwave/")
    foreach(line ${lines})
      if(line MATCHES "\"trackwave/([^/\"]+)/")
        set(target ${CMAKE_MATCH_1})
        if(NOT target IN_LIST allowed_${m})
          file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
          string(REPLACE ";" ", " links "${allowed_${m}}")
          string(APPEND violations "${rel}: module ${m} includes trackwave/${target}/, but it may include only ${links}\n")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "layering violated (link the module in src/CMakeLists.txt, or move the code):\n${violations}")
endif()
list(LENGTH modules n)
message(STATUS "layering: the includes of ${n} modules follow their dependencies")
