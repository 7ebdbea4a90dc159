// SPDX-License-Identifier: GPL-3.0-or-later
#include "present/csv.hpp"

namespace trackwave::cli::present {

namespace {
bool IsBlank(char c) { return c == ' ' || c == '\t'; }
}  // namespace

std::string CsvField(std::string_view t) {
  const bool quote = t.find_first_of(",\"\r\n") != std::string_view::npos ||
                     (!t.empty() && (IsBlank(t.front()) || IsBlank(t.back())));
  if (!quote) return std::string(t);
  std::string out = "\"";
  for (char c : t) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void CsvWriter::Row(const std::vector<std::string>& fields) {
  for (std::size_t k = 0; k < fields.size(); ++k) out_ << (k ? "," : "") << CsvField(fields[k]);
  out_ << '\n';
}

void CsvWriter::Row(std::initializer_list<std::string_view> fields) {
  bool first = true;
  for (const auto f : fields) {
    out_ << (first ? "" : ",") << CsvField(f);
    first = false;
  }
  out_ << '\n';
}

void CsvWriter::Comment(std::string_view text) { out_ << "# " << text << '\n'; }

}  // namespace trackwave::cli::present
