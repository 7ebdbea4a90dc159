// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one CSV writer of the command line (RFC 4180): every command's CSV goes through it.
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace trackwave::cli::present {

/// A CSV field (RFC 4180): quoted, with quotes doubled, when it holds a comma, a quote, a line
/// break or leading/trailing space or tab; as it is otherwise.
std::string CsvField(std::string_view text);

/// Writes rows of fields, each quoted by CsvField, separated by commas, ended by "\n". Numbers
/// are formatted before they are handed over (present/numbers.hpp), so that each command keeps
/// its columns' precision.
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {}
  void Row(const std::vector<std::string>& fields);
  void Row(std::initializer_list<std::string_view> fields);
  /// A comment line "# text" (spectrum's provenance lines), not quoted.
  void Comment(std::string_view text);

 private:
  std::ostream& out_;
};

}  // namespace trackwave::cli::present
