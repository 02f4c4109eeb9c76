// Test helpers: run a shell command (or the ofs CLI) and collect its output and exit status.
#pragma once
#include <sys/wait.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <utility>

namespace ofs::testing {

// The exit status of a finished child (from wait/pclose), or -1 if it did not exit normally.
inline int exit_status(int st) { return WIFEXITED(st) ? WEXITSTATUS(st) : -1; }

// stdout of `cmd` run by /bin/sh, and its exit status (-1 if it could not be started).
inline std::pair<std::string, int> capture(const std::string& cmd) {
  std::string out;
  FILE* f = ::popen(cmd.c_str(), "r");
  if (!f) return {out, -1};
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  return {out, exit_status(::pclose(f))};
}

// One run of the `ofs` CLI (OFS_CLI, defined by the build for tests) with no display: its exit
// status, stdout and stderr. `tag` names the temporary stderr file (one per process).
struct CliResult {
  int status = -1;
  std::string out, err;
};
inline CliResult run_ofs(const std::string& args, const std::string& tag = "cli") {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("ofs_" + tag + "_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string("env -u DISPLAY '") + OFS_CLI + "' " + args + " 2>'" + err_file.string() + "'";
  CliResult r;
  std::tie(r.out, r.status) = capture(cmd);
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace ofs::testing
