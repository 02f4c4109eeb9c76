// Test helper: run a shell command and collect its standard output and exit status.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>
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

}  // namespace ofs::testing
