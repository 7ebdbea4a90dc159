// SPDX-License-Identifier: GPL-3.0-or-later
// The commands' option parsing on its own (ParseX): defaults and refused values, with no
// database anywhere (a path that does not exist is fine: parsing opens nothing).
#include <gtest/gtest.h>

#include <sstream>

#include "commands/commands.hpp"

namespace trackwave::cli {
namespace {

struct Quiet {
  std::ostringstream out, err;
  Context ctx{Verbosity::kNormal, false, out, err};
};

TEST(ParseCommands, RunsDefaultsToATableOfEveryLine) {
  Quiet q;
  const auto o = ParseRuns({"--db", "/nonexistent/t.db"}, q.ctx);
  EXPECT_EQ(o.db, "/nonexistent/t.db");
  EXPECT_FALSE(o.line);
  EXPECT_EQ(o.format, present::Format::kTable);
  EXPECT_EQ(ParseRuns({"--db", "x", "--line", "HSR-A", "--format", "csv"}, q.ctx).format, present::Format::kCsv);
}

TEST(ParseCommands, AFormatOutsideTheKindsChoicesIsAUsageError) {
  Quiet q;
  EXPECT_THROW(ParseRuns({"--db", "x", "--format", "markdown"}, q.ctx), UsageError);
  EXPECT_THROW(ParseSections({"--db", "x", "--run", "1", "--format", "xml"}, q.ctx), UsageError);
}

TEST(ParseCommands, FindingsRefusesASeverityOutsideOneToThree) {
  Quiet q;
  const auto o = ParseFindings({"--db", "x"}, q.ctx);
  EXPECT_EQ(o.query.min_severity, 1);
  EXPECT_FALSE(o.query.run);
  try {
    ParseFindings({"--db", "x", "--min-severity", "4"}, q.ctx);
    FAIL() << "--min-severity 4 accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--min-severity 4: expected 1, 2 or 3");
  }
  EXPECT_EQ(*ParseFindings({"--db", "x", "--run", "7"}, q.ctx).query.run, 7);
}

TEST(ParseCommands, SectionsNeedsARun) {
  Quiet q;
  EXPECT_THROW(ParseSections({"--db", "x"}, q.ctx), UsageError);
  EXPECT_EQ(ParseSections({"--db", "x", "--run", "3"}, q.ctx).run_id, 3);
}

}  // namespace
}  // namespace trackwave::cli
