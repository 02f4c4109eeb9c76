// The CLI's sub-commands: each src/cli/cmd_*.cpp registers one with OFS_COMMAND, and main()
// dispatches by name. Args is the small option parser they share (unknown options are errors).
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace ofs::cli {

// Parsed command line of one sub-command: positionals, "--key value" options, "--flag"s.
class Args {
 public:
  // `value_options` take one value ("--camera X"); `flags` take none. Anything else that starts
  // with "--" throws ofs::Error("unknown option ...").
  Args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
       const std::set<std::string>& flags);
  const std::vector<std::string>& positional() const { return positional_; }
  std::optional<std::string> get(const std::string& option) const;
  bool has(const std::string& flag) const { return flags_.count(flag) > 0; }
  // Throws ofs::Error unless there are exactly n positionals (names them in `usage`).
  void expect_positional(std::size_t n, const std::string& usage) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

struct Command {
  std::string name;
  std::string usage;  // one line: "info SCENE [--json]"
  int (*run)(const std::vector<std::string>& args);
};

std::vector<Command>& command_table();

struct RegisterCommand {
  explicit RegisterCommand(Command c) { command_table().push_back(std::move(c)); }
};

}  // namespace ofs::cli

#define OFS_COMMAND_CAT2(a, b) a##b
#define OFS_COMMAND_CAT(a, b) OFS_COMMAND_CAT2(a, b)
// Registers a sub-command: OFS_COMMAND("info", "info SCENE [--json]", run_info);
#define OFS_COMMAND(name, usage, fn) \
  static ::ofs::cli::RegisterCommand OFS_COMMAND_CAT(ofs_cmd_, __LINE__)({name, usage, fn})
