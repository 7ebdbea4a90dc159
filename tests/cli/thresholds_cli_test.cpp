// SPDX-License-Identifier: GPL-3.0-or-later
// thresholds --format table: the markdown's columns, aligned, for every vehicle and the envelope.
#include <gtest/gtest.h>

#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include "../app/test_support.hpp"
#include "run_cli.hpp"

namespace {

using trackwave::testing::RunTrackwave;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// The cells of the markdown tables' rows ("| 250 | 75.4 | ... |"), header and rule lines left out.
std::vector<std::vector<std::string>> MarkdownRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : Lines(text)) {
    if (line.rfind("| ", 0) != 0 || line.find("speed (km/h)") != std::string::npos) continue;
    std::vector<std::string> cells;
    std::istringstream in(line.substr(1));
    for (std::string cell; std::getline(in, cell, '|');) cells.push_back(Words(cell).at(0));
    rows.push_back(cells);
  }
  return rows;
}

TEST(ThresholdsCli, TableFormatHasTheMarkdownsRowsAligned) {
  const auto dir = trackwave::testing::FreshTestDir("trackwave_thresholds_cli");
  const std::string args =
      "thresholds --vehicle sample_data/vehicles/crh380.toml --vehicle sample_data/vehicles/manchester_benchmark.toml "
      "--speeds 250,300,350 --protocol steady --monotone --format ";
  const auto table = RunTrackwave(args + "table", dir), markdown = RunTrackwave(args + "markdown", dir);
  ASSERT_EQ(table.status, 0) << table.err;
  ASSERT_EQ(markdown.status, 0) << markdown.err;
  const auto expected = MarkdownRows(markdown.out);
  ASSERT_EQ(expected.size(), 9u);  // 3 speeds of 2 vehicles and of the envelope
  std::vector<std::vector<std::string>> rows;
  std::size_t headers = 0, width = 0;
  for (const auto& line : Lines(table.out)) {
    if (line.find("speed_kmh") != std::string::npos) {
      ++headers;
      EXPECT_EQ(Words(line).size(), 11u) << line;  // with --monotone: monotone_mm
      EXPECT_NE(line.find("monotone_mm"), std::string::npos);
      width = line.size();
    } else if (const auto first = line.find_first_not_of(' ');
               first != std::string::npos && std::isdigit(static_cast<unsigned char>(line[first]))) {
      EXPECT_EQ(line.size(), width) << "not aligned with its header: " << line;  // right-aligned columns
      rows.push_back(Words(line));
    }
  }
  EXPECT_EQ(headers, 3u);
  EXPECT_EQ(rows, expected);
  EXPECT_NE(table.out.find("envelope: longest sensitive wavelength, smallest amplitude\n"), std::string::npos);
  EXPECT_NE(table.out.find("regression: a_max = "), std::string::npos);
}

}  // namespace
