// ofs: the command-line tool. Dispatches to the registered sub-commands; user errors
// (ofs::Error) print one line "ofs: ..." and exit 2.
#include <algorithm>
#include <exception>
#include <iostream>

#include "geometry/error.h"
#include "src/cli/command.h"

namespace ofs::cli {

std::vector<Command>& command_table() {
  static std::vector<Command> table;
  return table;
}

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
           const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string key = a, value;
      bool inline_value = false;
      if (auto eq = a.find('='); eq != std::string::npos) {
        key = a.substr(0, eq);
        value = a.substr(eq + 1);
        inline_value = true;
      }
      if (value_options.count(key)) {
        if (!inline_value) {
          if (i + 1 >= argv.size()) throw Error("option " + key + " needs a value");
          value = argv[++i];
        }
        values_[key] = value;
      } else if (flags.count(key) && !inline_value) {
        flags_.insert(key);
      } else {
        throw Error("unknown option '" + a + "'");
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::optional<std::string> Args::get(const std::string& option) const {
  auto it = values_.find(option);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

void Args::expect_positional(std::size_t n, const std::string& usage) const {
  if (positional_.size() != n) throw Error("usage: ofs " + usage);
}

}  // namespace ofs::cli

static void print_usage(std::ostream& out) {
  auto table = ofs::cli::command_table();
  std::sort(table.begin(), table.end(), [](auto& a, auto& b) { return a.name < b.name; });
  out << "usage: ofs COMMAND ...\n";
  for (const auto& c : table) out << "  ofs " << c.usage << "\n";
}

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help") {
    print_usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  std::string name = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : ofs::cli::command_table()) {
    if (c.name != name) continue;
    try {
      return c.run(args);
    } catch (const ofs::Error& e) {
      std::cerr << "ofs " << name << ": " << e.what() << "\n";
      return 2;
    } catch (const std::bad_alloc&) {
      std::cerr << "ofs " << name << ": out of memory\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "ofs " << name << ": internal error: " << e.what() << "\n";
      return 3;
    }
  }
  std::cerr << "ofs: unknown command '" << name << "'\n";
  print_usage(std::cerr);
  return 2;
}
