// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/date.hpp"

#include <cctype>
#include <cstdio>

#include "trackwave/core/error.hpp"

namespace trackwave {

long long DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const long long yoe = y - era * 400;
  const long long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

std::string IsoDateFromDays(long long z) {
  z += 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const long long doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  const long long d = doy - (153 * mp + 2) / 5 + 1;
  const long long m = mp < 10 ? mp + 3 : mp - 9;
  const long long y = yoe + era * 400 + (m <= 2);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lld", y, m, d);
  return buf;
}

namespace {
bool Digits(std::string_view s, std::size_t at, std::size_t n, int* out) {
  if (at + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    v = v * 10 + (s[i] - '0');
  }
  *out = v;
  return true;
}
std::optional<long long> Valid(int y, int m, int d) {
  if (y < 1900 || y > 2199 || m < 1 || m > 12 || d < 1 || d > 31) return std::nullopt;
  const long long days = DaysFromCivil(y, m, d);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", y, m, d);
  if (IsoDateFromDays(days) != buf) return std::nullopt;  // 31 April, 29 February 2027, ...
  return days;
}
}  // namespace

std::optional<long long> ParseIsoDate(std::string_view t) {
  int y, m, d;
  if (t.size() != 10 || t[4] != '-' || t[7] != '-' || !Digits(t, 0, 4, &y) || !Digits(t, 5, 2, &m) || !Digits(t, 8, 2, &d))
    return std::nullopt;
  return Valid(y, m, d);
}

namespace {
// After the date: nothing, or a separator and a time H:MM[:SS[.fff]] with an optional AM/PM.
bool TimeTail(std::string_view t) {
  if (t.empty()) return true;
  if (t[0] != ' ' && t[0] != 'T') return false;
  std::size_t i = 1;
  while (i < t.size() && t[i] == ' ') ++i;
  int hour, minute, second;
  const std::size_t h = i + 1 < t.size() && std::isdigit(static_cast<unsigned char>(t[i + 1])) ? 2 : 1;
  if (!Digits(t, i, h, &hour) || i + h >= t.size() || t[i + h] != ':' || !Digits(t, i + h + 1, 2, &minute))
    return false;
  i += h + 3;
  if (i < t.size() && t[i] == ':') {
    if (!Digits(t, i + 1, 2, &second) || second > 60) return false;
    i += 3;
    if (i < t.size() && t[i] == '.') {
      ++i;
      while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
    }
  }
  if (minute > 59 || hour > 23) return false;
  std::string_view rest = t.substr(i);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  if (rest.empty() || rest == "Z") return true;
  if (rest.size() == 2 && (rest[1] == 'M' || rest[1] == 'm') &&
      (rest[0] == 'A' || rest[0] == 'a' || rest[0] == 'P' || rest[0] == 'p'))
    return hour >= 1 && hour <= 12;
  return false;
}
}  // namespace

std::optional<std::string> NormaliseRecordingDate(std::string_view t) {
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  int y = 0, m = 0, d = 0;
  std::size_t end = 0;
  if (t.size() >= 10 && t[4] == '-' && t[7] == '-' && Digits(t, 0, 4, &y) && Digits(t, 5, 2, &m) && Digits(t, 8, 2, &d)) {
    end = 10;
  } else {
    // D.M.YYYY or D/M/YYYY: one or two digits, the same separator twice, four digits.
    auto number = [&](std::size_t& at, int* out) {
      const std::size_t n = at + 1 < t.size() && std::isdigit(static_cast<unsigned char>(t[at + 1])) ? 2 : 1;
      if (!Digits(t, at, n, out)) return false;
      at += n;
      return true;
    };
    std::size_t at = 0;
    if (!number(at, &d) || at >= t.size() || (t[at] != '.' && t[at] != '/')) return std::nullopt;
    const char sep = t[at++];
    if (!number(at, &m) || at >= t.size() || t[at] != sep || !Digits(t, at + 1, 4, &y)) return std::nullopt;
    end = at + 5;
    if (end < t.size() && std::isdigit(static_cast<unsigned char>(t[end]))) return std::nullopt;
  }
  if (!Valid(y, m, d) || !TimeTail(t.substr(end))) return std::nullopt;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", y, m, d);
  return std::string(buf);
}

std::optional<std::string> DateFromText(std::string_view text, std::string_view pattern) {
  bool has_y = false, has_m = false, has_d = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    const char c = i + 1 < pattern.size() ? pattern[i + 1] : '\0';
    if (c == 'Y') has_y = true;
    else if (c == 'm') has_m = true;
    else if (c == 'd') has_d = true;
    else if (c != '%')
      throw ConfigError("date pattern \"" + std::string(pattern) + "\": unknown directive %" + std::string(1, c) +
                        " (expected %Y, %m, %d or %%)");
    ++i;
  }
  if (!has_y || !has_m || !has_d)
    throw ConfigError("date pattern \"" + std::string(pattern) + "\": expected %Y, %m and %d");
  for (std::size_t start = 0; start < text.size(); ++start) {
    int y = 0, m = 0, d = 0;
    std::size_t at = start;
    bool ok = true;
    for (std::size_t i = 0; ok && i < pattern.size(); ++i) {
      if (pattern[i] == '%' && i + 1 < pattern.size() && pattern[i + 1] != '%') {
        const char c = pattern[++i];
        const std::size_t n = c == 'Y' ? 4 : 2;
        ok = Digits(text, at, n, c == 'Y' ? &y : c == 'm' ? &m : &d);
        at += n;
      } else {
        if (pattern[i] == '%') ++i;
        ok = at < text.size() && text[at] == pattern[i];
        ++at;
      }
    }
    if (ok && Valid(y, m, d)) return IsoDateFromDays(DaysFromCivil(y, m, d));
  }
  return std::nullopt;
}

}  // namespace trackwave
