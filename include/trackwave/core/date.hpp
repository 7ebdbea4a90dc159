// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Calendar dates (proleptic Gregorian) as day numbers, for run dates and trend projections.
#include <optional>
#include <string>
#include <string_view>

namespace trackwave {

/// Days since 1970-01-01 of a valid date (H. Hinnant's days_from_civil algorithm).
long long DaysFromCivil(int year, int month, int day);
/// "YYYY-MM-DD" of a day number.
std::string IsoDateFromDays(long long days);
/// The day number of "YYYY-MM-DD" (a real calendar date, 1900-2199); empty otherwise.
std::optional<long long> ParseIsoDate(std::string_view text);

/// A recording date as exports write it, as "YYYY-MM-DD": ISO "2025-10-15", the Finnish
/// "15.10.2025" and the RAITA "22/11/2022" (day first, as the real export's 22/11 shows; one- or
/// two-digit day and month), each optionally followed by a time ("T07:44:40", " 7:44:40 AM").
/// Empty for anything else (an invalid calendar date, a month-first "11/22/2022", text).
std::optional<std::string> NormaliseRecordingDate(std::string_view text);

/// The first date in `text` laid out as `pattern` (strftime-like: %Y four digits, %m and %d two,
/// %% a percent sign, any other character itself), as "YYYY-MM-DD"; empty when none matches.
/// E.g. pattern "%Y%m%d" finds 2026-12-18 in "HSR-A_up_20261218.csv". Throws ConfigError when
/// the pattern lacks %Y, %m or %d or has another % directive.
std::optional<std::string> DateFromText(std::string_view text, std::string_view pattern);

}  // namespace trackwave
