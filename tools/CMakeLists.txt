# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(make_sample_data make_sample_data.cpp)
target_link_libraries(make_sample_data PRIVATE trackwave::dsp fmt::fmt)
