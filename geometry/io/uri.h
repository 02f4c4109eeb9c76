// URI helpers shared by the glTF loader and saver.
#pragma once
#include <string>

namespace ofs {

// Percent-decoding of a relative URI reference ("my%20file.bin" -> "my file.bin"); malformed
// escapes are kept as they are. Safe on untrusted input; O(length).
std::string uri_decode(const std::string& s);

}  // namespace ofs
