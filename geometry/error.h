// ofs::Error: the one exception type for errors a user can cause (bad file, unknown part,
// malformed option). Its message is one line naming the file or argument and what is wrong;
// the CLI prints it and exits 2.
#pragma once
#include <stdexcept>
#include <string>

namespace ofs {

struct Error : std::runtime_error {
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ofs
