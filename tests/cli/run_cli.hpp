// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running the trackwave binary from tests: exit status, stdout and stderr of one command line
// (run by /bin/sh in the source folder, so relative paths such as sample_data/ work).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace trackwave::testing {

struct CliResult {
  int status;  ///< exit status, or -1 if killed by a signal
  std::string out;
  std::string err;
};

inline std::string SlurpFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs `trackwave ARGS` with `env` (e.g. "VAR=1 ") in front; captures into files of `scratch`.
/// `exe`: the binary to run (another user's copy, see ExeForUser).
inline CliResult RunTrackwave(const std::string& args, const std::filesystem::path& scratch, const std::string& env = "",
                              const std::string& exe = TRACKWAVE_EXE) {
  const auto out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd = std::string("cd ") + TRACKWAVE_SOURCE_DIR + " && " + env + exe + " " + args +
                          " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  CliResult r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, SlurpFile(out), SlurpFile(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// The trackwave binary for another user, who may not reach the build (a checkout in a private
/// directory, mode 0700, as a home often is): a copy in `dir` (made, mode 0755), returned if
/// `as` (the command prefix that switches user, e.g. "runuser -u nobody -- ") runs it, else
/// empty (a directory on the way to `dir` is closed to that user too: the caller skips).
/// Relative paths still work for that user: the commands run in the source folder, and a path
/// is looked up from the current directory without searching the directories above it.
inline std::string ExeForUser(const std::string& as, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);
  const fs::path copy = dir / "trackwave";
  fs::copy_file(TRACKWAVE_EXE, copy, fs::copy_options::overwrite_existing);
  const std::string probe = as + copy.string() + " --version >/dev/null 2>&1 </dev/null";
  return std::system(probe.c_str()) == 0 ? copy.string() : std::string();
}

/// A step of a run (a trace::Mark name) and the how-manyth time it is reached: where
/// TRACKWAVE_TEST_STOP_AT stops the process (core/test_hooks.hpp, docs/testing.md).
struct Step {
  std::string name;
  int count;
  std::string Env() const { return "TRACKWAVE_TEST_STOP_AT='" + name + ":" + std::to_string(count) + "' "; }
  std::string Describe() const { return "at step \"" + name + "\" #" + std::to_string(count); }
};

/// Starts `/bin/sh -c CMD`; CMD ends in `exec trackwave ...`, so the pid is trackwave's.
inline pid_t StartShell(const std::string& cmd) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// Waits until `pid` stops itself at its step (true) or ends (false; `*status` its wait status).
inline bool WaitUntilStopped(pid_t pid, int* status) {
  for (;;) {
    if (waitpid(pid, status, WUNTRACED) == pid) return WIFSTOPPED(*status);
    if (errno != EINTR) return false;
  }
}

/// Starts CMD (run with the step's TRACKWAVE_TEST_STOP_AT in front of it by the caller) and
/// kills it with SIGKILL where it stopped itself: a crash at that step. False if it ended
/// without reaching the step (then the test proves nothing there, and says so).
inline bool KilledAtStep(const std::string& cmd) {
  const pid_t pid = StartShell(cmd);
  int status = 0;
  if (!WaitUntilStopped(pid, &status)) return false;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

/// Waits until `file` holds `text` (true) or the process `pid` ends (false; `*status` its
/// wait status). Polls: what it waits for is the text, not a time.
inline bool WaitForText(const std::filesystem::path& file, const std::string& text, pid_t pid, int* status) {
  for (;;) {
    if (SlurpFile(file).find(text) != std::string::npos) return true;
    if (waitpid(pid, status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace trackwave::testing
