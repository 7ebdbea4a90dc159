// SPDX-License-Identifier: GPL-3.0-or-later
// The bad-input corpus (tests/data/bad/cases.txt): every case runs the trackwave binary and
// must exit with its stated status and message fragment, leaving the database, every input
// file and the scratch folder exactly as they were (nothing half-written, no temporary left).
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <SQLiteCpp/SQLiteCpp.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using trackwave::testing::RunTrackwave;
using trackwave::testing::SlurpFile;

struct Case {
  std::string name, args, fragment;
  int status = 0;
  int line = 0;
};

// The case's test name: its name with every character but [A-Za-z0-9_] made '_' (gtest's rule).
std::string TestName(const Case& c) {
  std::string out = c.name;
  for (char& ch : out)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') ch = '_';
  return out;
}

// What gtest prints for a case (ctest's listing, failure messages): its name and line.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name << " (cases.txt line " << c.line << ")"; }

std::string TrimCopy(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<Case> LoadCases() {
  const fs::path manifest = fs::path(TRACKWAVE_SOURCE_DIR) / "tests/data/bad/cases.txt";
  std::ifstream in(manifest);
  std::vector<Case> cases;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (TrimCopy(line).empty() || TrimCopy(line)[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    while (true) {
      const auto bar = line.find(" | ", start);
      f.push_back(TrimCopy(line.substr(start, bar == std::string::npos ? std::string::npos : bar - start)));
      if (bar == std::string::npos) break;
      start = bar + 3;
    }
    // A fragment may itself hold " | ": everything after the third separator belongs to it.
    if (f.size() < 4) {
      cases.push_back({"manifest_line_" + std::to_string(n), "", "malformed manifest line", -1, n});
      continue;
    }
    std::string fragment = f[3];
    for (std::size_t k = 4; k < f.size(); ++k) fragment += " | " + f[k];
    cases.push_back({f[0], f[1], fragment, std::stoi(f[2]), n});
  }
  return cases;
}

std::string Sha256(const std::string& bytes) {
  unsigned char d[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), d, &len, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned i = 0; i < len; ++i) hex += "0123456789abcdef"[d[i] >> 4], hex += "0123456789abcdef"[d[i] & 15];
  return hex;
}

// Path -> content hash of every file under the folders a command may read.
std::map<std::string, std::string> Snapshot(const std::vector<fs::path>& roots) {
  std::map<std::string, std::string> out;
  for (const auto& root : roots)
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file()) out[e.path().string()] = Sha256(SlurpFile(e.path()));
  return out;
}

// Everything a database holds, as text: schema version, every table's rows in rowid order.
std::string DumpDatabase(const fs::path& db) {
  SQLite::Database d(db.string(), SQLite::OPEN_READONLY);
  std::string out = "user_version " + std::to_string(d.execAndGet("PRAGMA user_version").getInt()) + "\n";
  out += "integrity " + d.execAndGet("PRAGMA integrity_check").getString() + "\n";
  SQLite::Statement tables(d, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name");
  while (tables.executeStep()) {
    const std::string t = tables.getColumn(0).getString();
    out += "table " + t + "\n";
    SQLite::Statement rows(d, "SELECT * FROM \"" + t + "\"");
    while (rows.executeStep()) {
      for (int c = 0; c < rows.getColumnCount(); ++c) {
        const auto col = rows.getColumn(c);
        out += col.isNull() ? std::string("NULL") : std::string(static_cast<const char*>(col.getBlob()), col.getBytes());
        out += '\x1f';
      }
      out += '\n';
    }
  }
  return out;
}

std::set<std::string> Listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(e.path().lexically_relative(dir).string());
  return out;
}

class Corpus : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() {
    template_dir_ = fs::temp_directory_path() / ("trackwave_corpus_template_" + std::to_string(getpid()));
    fs::remove_all(template_dir_);
    fs::create_directories(template_dir_);
    const auto db = (template_dir_ / "t.db").string();
    auto r = RunTrackwave("ingest sample_data/line_a_up.csv --db " + db, template_dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    r = RunTrackwave("analyze --db " + db + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv "
                     "--line-speed-kmh 350", template_dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    // {multi_db}: that database and two runs that cannot be aligned to run 1.
    const auto multi = (template_dir_ / "m.db").string();
    fs::copy_file(db, multi);
    r = RunTrackwave("ingest tests/data/bad/runs/far_away.csv tests/data/bad/runs/other_line.csv --db " + multi,
                     template_dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(template_dir_); }

  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trackwave_corpus_" + std::to_string(getpid()) + "_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }

  static fs::path template_dir_;
  fs::path dir_;
};
fs::path Corpus::template_dir_;

void Replace(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

TEST_P(Corpus, FailsCleanly) {
  const Case& c = GetParam();
  ASSERT_GE(c.status, 0) << "tests/data/bad/cases.txt line " << c.line << ": expected 4 fields separated by \" | \"";
  const fs::path src = TRACKWAVE_SOURCE_DIR;
  const fs::path scratch = dir_ / "run";  // what the command may see: nothing may appear or change in it
  std::string args = c.args, fragment = c.fragment, env = "TRACKWAVE_BUSY_TIMEOUT_MS=300 ", prefix,
              exe = TRACKWAVE_EXE;
  std::optional<fs::path> db;
  std::optional<SQLite::Database> holder;
  auto copy_db = [&](const char* name) {
    db = scratch / name;
    fs::copy_file(template_dir_ / "t.db", *db);
    return db->string();
  };
  if (args.find("{db}") != std::string::npos) Replace(args, "{db}", copy_db("t.db"));
  if (args.find("{multi_db}") != std::string::npos) {
    db = scratch / "m.db";
    fs::copy_file(template_dir_ / "m.db", *db);
    Replace(args, "{multi_db}", db->string());
  }
  if (args.find("{newer_db}") != std::string::npos) {
    Replace(args, "{newer_db}", copy_db("newer.db"));
    SQLite::Database(db->string(), SQLite::OPEN_READWRITE).exec("PRAGMA user_version = 99");
  }
  if (args.find("{damaged_json_db}") != std::string::npos) {
    Replace(args, "{damaged_json_db}", copy_db("damaged_json.db"));
    SQLite::Database(db->string(), SQLite::OPEN_READWRITE)
        .exec("UPDATE analyses SET warnings_json = '[\"unterminated' WHERE run_id = 1; "
              "UPDATE runs SET metadata_json = '{\"line\": ' WHERE id = 1");
  }
  if (args.find("{readonly_db}") != std::string::npos) {
    Replace(args, "{readonly_db}", copy_db("readonly.db"));
    fs::permissions(*db, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    fs::permissions(scratch, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                 fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    // root writes through any permission: run the command as nobody, who cannot, from a copy
    // of the binary it can reach wherever the checkout lives.
    if (geteuid() == 0) {
      prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
      exe = trackwave::testing::ExeForUser(prefix, dir_ / "bin");
      if (exe.empty())
        GTEST_SKIP() << "nobody cannot run a copy of trackwave in " << (dir_ / "bin")
                     << ": a directory above it is closed to other users; set TMPDIR to one every user can reach";
    }
  }
  if (args.find("{locked_db}") != std::string::npos) {
    Replace(args, "{locked_db}", copy_db("locked.db"));
    holder.emplace(db->string(), SQLite::OPEN_READWRITE);
    holder->exec("BEGIN IMMEDIATE");
  }
  const fs::path out = scratch / "out.csv";
  Replace(args, "{out}", out.string());
  Replace(args, "{missing_db}", (scratch / "missing.db").string());
  Replace(fragment, "{missing_db}", (scratch / "missing.db").string());
  Replace(args, "{missing}", (dir_ / "no_such_file").string());
  if (args.find("{long_line}") != std::string::npos) {
    const fs::path f = dir_ / "long_line.csv";
    std::ofstream(f, std::ios::binary) << "chainage_m,ll_left_mm\n0," << std::string(5u << 20, '7');
    Replace(args, "{long_line}", f.string());
  }
  Replace(args, "{bad}", "tests/data/bad");
  Replace(fragment, "{bad}", "tests/data/bad");

  const std::vector<fs::path> inputs{src / "tests/data", src / "sample_data"};
  const auto before = Snapshot(inputs);
  const auto listing = Listing(scratch);
  const std::string dump = db && !holder ? DumpDatabase(*db) : std::string();
  const auto r = RunTrackwave(args, dir_, env + prefix, exe);
  if (holder) holder->exec("ROLLBACK");

  EXPECT_EQ(r.status, c.status) << "case " << c.name << " (cases.txt line " << c.line << "): trackwave " << args
                                << "\nstderr: " << r.err;
  EXPECT_NE((r.err + r.out).find(fragment), std::string::npos)
      << "case " << c.name << ": message fragment \"" << fragment << "\" not in\nstderr: " << r.err
      << "\nstdout: " << r.out.substr(0, 2000);
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_TRUE(before == Snapshot(inputs)) << "case " << c.name << " changed an input file";
  EXPECT_FALSE(fs::exists(out)) << "case " << c.name << " left " << out;
  EXPECT_FALSE(fs::exists(dir_ / "no_such_file")) << "case " << c.name << " created {missing}";
  if (c.status != 0) {
    // Nothing new beside the database, no temporary, no journal left behind.
    // SQLite's own WAL side files of the database may come and go with a connection.
    auto without_wal = [&](std::set<std::string> files) {
      if (db)
        for (const auto* side : {"-wal", "-shm"}) files.erase(db->filename().string() + side);
      return files;
    };
    EXPECT_EQ(without_wal(Listing(scratch)), without_wal(listing)) << "case " << c.name << " left files in the scratch folder";
    if (db) {
      const std::string after = DumpDatabase(*db);
      EXPECT_NE(after.find("integrity ok"), std::string::npos) << after.substr(0, 200);
      if (!dump.empty()) {
        EXPECT_TRUE(after == dump) << "case " << c.name << " changed the database";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BadInput, Corpus, ::testing::ValuesIn(LoadCases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return TestName(info.param); });

TEST(CorpusManifest, HasAtLeastSixtyCasesWithUniqueNames) {
  const auto cases = LoadCases();
  std::set<std::string> names;
  for (const auto& c : cases) EXPECT_TRUE(names.insert(TestName(c)).second) << "duplicate case name " << TestName(c);
  EXPECT_GE(cases.size(), 60u);
}

}  // namespace
