// Test helper: the Khronos glTF-Validator (npm, tools/validate-gltf.js) on a written file.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

#include "shell.h"

namespace ofs::testing {

inline bool validator_installed() {
  return std::system("command -v node >/dev/null 2>&1") == 0 &&
         std::filesystem::exists(std::filesystem::path(OFS_SOURCE_DIR) /
                                 "tools/node_modules/gltf-validator/package.json");
}

// "" when the file has 0 errors, else why. Not installed: "" (callers that need it say so).
inline std::string validator_problem(const std::filesystem::path& file) {
  if (!validator_installed()) return "";
  const auto [out, status] =
      capture("node '" + std::string(OFS_SOURCE_DIR) + "/tools/validate-gltf.js' '" + file.string() + "' 2>&1");
  if (status == 0 && out.rfind("errors 0 ", 0) == 0) return "";
  return out.empty() ? "validator exit " + std::to_string(status) : out;
}

}  // namespace ofs::testing
