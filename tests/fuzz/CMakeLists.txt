# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer harnesses (clang only: configure with -DTRACKWAVE_FUZZ=ON and CXX=clang++; tools/fuzz.sh
# does). The libraries are built with -fsanitize=fuzzer-no-link,address,undefined (top level).
foreach(h reader profile params tables)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_reader PRIVATE trackwave::io)
target_link_libraries(fuzz_profile PRIVATE trackwave::io)
target_link_libraries(fuzz_params PRIVATE trackwave::params)
target_link_libraries(fuzz_tables PRIVATE trackwave::scoring)
