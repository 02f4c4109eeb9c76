// libFuzzer target for the scene loader (load_scene: glTF .glb/.gltf, STL, OBJ, OFF, PLY, and
// STEP, IGES, BREP through OpenCASCADE). Each input is written to a private temporary folder
// under an extension chosen from its first bytes ("glTF" -> .glb, '{' -> .gltf, "ply" -> .ply,
// "ISO-10303-21" -> .step, "DBRep_DrawableShape" or "CASCADE Topology" -> .brep, an 80-column
// first line with 'S' or 'G' in column 73 -> .igs, "OFF" near the start -> .off, "solid" ->
// .stl, a line starting v/f/#/o/g -> .obj, else binary .stl), so real model files and the
// tests/data/bad corpus work unchanged as seeds. OCCT reads CAD inputs in a child process (see
// geometry/io/cad_load.h): its crashes and hangs come back as error lines, and OCCT's own code is
// not instrumented, so those inputs exercise our pre-checks, the checks on OCCT's model and
// the child's protocol. The contract under test: load_scene either
// returns a scene or throws ofs::Error with a one-line message naming the file; anything else
// (another exception, a crash, a sanitizer report, a leak, a time-out) is a bug.
// Built and run by scripts/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"

namespace {

namespace fs = std::filesystem;

const fs::path& work_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("ofs_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

bool starts(const std::uint8_t* d, std::size_t n, const char* s) {
  const std::size_t k = std::strlen(s);
  return n >= k && std::memcmp(d, s, k) == 0;
}

const char* extension_for(const std::uint8_t* d, std::size_t n) {
  if (starts(d, n, "glTF")) return ".glb";
  std::size_t i = 0;
  while (i < n && (d[i] == ' ' || d[i] == '\n' || d[i] == '\r' || d[i] == '\t')) ++i;
  if (i < n && d[i] == '{') return ".gltf";
  if (starts(d, n, "ply")) return ".ply";
  if (starts(d + i, n - i, "ISO-10303-21")) return ".step";
  if (starts(d, n, "DBRep_DrawableShape") || starts(d, n, "CASCADE Topology")) return ".brep";
  if (n > 73 && (d[72] == 'S' || d[72] == 'G') && std::memchr(d, '\n', 72) == nullptr) return ".igs";
  for (std::size_t k = 0; k + 3 <= n && k < 16; ++k)
    if (std::memcmp(d + k, "OFF", 3) == 0) return ".off";
  if (starts(d + i, n - i, "solid")) return ".stl";
  if (i < n && (d[i] == 'v' || d[i] == 'f' || d[i] == '#' || d[i] == 'o' || d[i] == 'g')) return ".obj";
  return ".stl";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path file = work_dir() / (std::string("input") + extension_for(data, size));
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const ofs::Scene scene = ofs::load_scene(file.string());
    if (scene.parts.empty()) {
      std::fprintf(stderr, "fuzz_load: load_scene returned a scene with no parts\n");
      std::abort();
    }
  } catch (const ofs::Error& e) {
    const std::string m = e.what();
    if (m.find('\n') != std::string::npos || m.rfind(file.string(), 0) != 0) {
      std::fprintf(stderr, "fuzz_load: error message is not one line naming the file: %s\n", m.c_str());
      std::abort();
    }
  }
  // Any other exception escapes and libFuzzer reports it as a crash (uncaught exception).
  std::error_code ec;
  fs::remove(file, ec);
  return 0;
}
