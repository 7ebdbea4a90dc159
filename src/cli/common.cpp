// SPDX-License-Identifier: GPL-3.0-or-later
#include "common.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "trackwave/app/formats.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/io/builtin_profiles.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::cli {

po::variables_map ParseArgs(const CommandSpec& spec, const std::vector<std::string>& args,
                            po::options_description& options, const po::positional_options_description* positional,
                            Context& ctx) {
  po::options_description common("Common options");
  common.add_options()("help,h", "show this help")("quiet,q", "print only results and errors")(
      "verbose,v", "print details of the work on stderr");
  po::options_description all;
  all.add(options).add(common);
  po::variables_map vm;
  try {
    auto parser = po::command_line_parser(args).options(all);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), vm);
    if (vm.count("help")) {
      ctx.out << "trackwave " << spec.name << ": " << spec.summary << "\n\nUsage: " << spec.usage << "\n\n"
              << all << "\nExample:\n  " << spec.example << "\n";
      throw HelpShown{};
    }
    po::notify(vm);
  } catch (const po::required_option& e) {
    // A missing positional argument is no "--files" to the user: named by what it is.
    const std::string name = e.get_option_name();
    if (positional && positional->max_total_count() > 0 && name == "--" + positional->name_for_position(0))
      if (const auto* o = options.find_nothrow(name.substr(2), false))
        throw UsageError(fmt::format("{}: no {} given (usage: {})", spec.name, o->description(), spec.usage));
    throw UsageError(fmt::format("{}: {} (see trackwave {} --help)", spec.name, e.what(), spec.name));
  } catch (const po::error& e) {
    throw UsageError(fmt::format("{}: {} (see trackwave {} --help)", spec.name, e.what(), spec.name));
  }
  if (vm.count("quiet")) ctx.verbosity = Verbosity::kQuiet;
  if (vm.count("verbose")) ctx.verbosity = Verbosity::kVerbose;
  return vm;
}

std::string CheckFormat(const std::string& format, const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), format) == allowed.end())
    throw UsageError(fmt::format("--format {}: expected one of {}", format, fmt::join(allowed, ", ")));
  return format;
}

std::vector<std::string> BuiltinProfileNames() {
  std::vector<std::string> names;
  for (const auto& p : io::BuiltinProfiles()) names.push_back(p.name);
  return names;
}

void AddProfileOptions(po::options_description& options, const std::string& default_text) {
  options.add_options()("profile", po::value<std::string>(),
                        ("built-in reader profile: " + fmt::format("{}", fmt::join(BuiltinProfileNames(), ", ")) +
                         " (default " + default_text + ")").c_str())(
      "profile-file", po::value<std::string>(), "reader profile TOML file for another layout (docs/formats.md)");
}

io::ReaderProfile ResolveProfile(const po::variables_map& vm) {
  if (vm.count("profile") && vm.count("profile-file"))
    throw UsageError("--profile and --profile-file: give one of them");
  if (vm.count("profile-file")) return io::LoadProfile(vm["profile-file"].as<std::string>());
  if (vm.count("profile")) return BuiltinProfileOption(vm["profile"].as<std::string>(), "--profile");
  return io::CanonicalProfile();
}

io::ReaderProfile BuiltinProfileOption(const std::string& name, const char* option) {
  try {
    return io::BuiltinProfileByName(name);
  } catch (const ConfigError& e) {
    throw UsageError(fmt::format("{} {}: {}", option, name, e.what()));
  }
}

Channel ParseChannelOption(const std::string& name) {
  auto c = ChannelFromName(name);
  if (!c)
    throw UsageError(fmt::format("--channel {}: expected one of ll_left, ll_right, al_left, al_right, gauge, "
                                 "cross_level, twist, speed, acc_z, acc_y", name));
  return *c;
}

std::string FileProfile::Named() const {
  return recognised ? fmt::format(" (profile {}, recognised from the header)", profile.name) : "";
}

std::string FileProfile::Explain(const std::string& path, const std::string& message) const {
  std::error_code ec;
  if (!unrecognised || !std::filesystem::is_regular_file(path, ec)) return message;
  return message + fmt::format(" (read as {}: the header fits none of the built-in profiles {}; give --profile NAME "
                               "or --profile-file F)", profile.name, fmt::join(BuiltinProfileNames(), ", "));
}

bool RecognisesProfile(const po::variables_map& vm) { return !vm.count("profile") && !vm.count("profile-file"); }

FileProfile ProfileForFile(const std::string& path, const io::ReaderProfile& given, bool recognise) {
  FileProfile out{given};
  if (!recognise) return out;
  try {
    out.profile = app::RecogniseProfile(path);
    out.recognised = out.profile.name != given.name;
  } catch (const InputError&) {
    out.unrecognised = true;  // read with `given`: its error says what is wrong
  }
  return out;
}

TrackRecord ReadRecordRecognised(const std::string& path, const io::ReaderProfile& given, bool recognise,
                                 FileProfile* how) {
  const FileProfile p = ProfileForFile(path, given, recognise);
  if (how) *how = p;
  try {
    return io::ReadRecordFile(path, p.profile);
  } catch (const InputError& e) {
    throw InputError(p.Explain(path, e.what()));
  }
}

TrackRecord LoadRecordFromArgs(const po::variables_map& vm, std::string* label, FileProfile* profile) {
  if (vm.count("run")) {
    if (!vm.count("db")) throw UsageError("--run needs --db");
    if (vm.count("file")) throw UsageError("give a FILE or --run, not both");
    store::Database db(vm["db"].as<std::string>(), store::OpenMode::kReadOnly);
    const long long id = vm["run"].as<long long>();
    if (!db.GetRun(id)) throw InputError(fmt::format("{}: no run with id {}", db.path(), id));
    if (label) *label = fmt::format("run {}", id);
    return db.LoadRecord(id);
  }
  if (!vm.count("file")) throw UsageError("give a FILE or --run ID --db DB");
  const auto path = vm["file"].as<std::string>();
  if (label) *label = path;
  return ReadRecordRecognised(path, ResolveProfile(vm), RecognisesProfile(vm), profile);
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  temp_ = fmt::format("{}.part-{}", path_, static_cast<long>(getpid()));
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(fmt::format("{}: cannot open for writing: {}", path_, std::strerror(errno)));
}

OutputFile::~OutputFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temp_, ignored);
}

void OutputFile::Commit() {
  out_.flush();
  if (!out_) throw InputError(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  out_.close();
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) throw InputError(fmt::format("{}: cannot replace with the new output: {}", path_, ec.message()));
  committed_ = true;
}

dsp::FilterResponse ParseFilterResponseOption(const std::string& text) {
  if (text != "single" && text != "squared")
    throw UsageError("--filter-response " + text + ": expected single or squared");
  return dsp::ParseFilterResponse(text);
}

}  // namespace trackwave::cli
