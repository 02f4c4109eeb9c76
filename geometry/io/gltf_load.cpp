// glTF 2.0 loading: GLB container checks, a JSON pre-pass (version, required extensions, URIs,
// buffer lengths), tinygltf for parsing and buffer decoding, then our own range checks on
// every accessor before any byte is read.
#include "geometry/io/gltf_load.h"
#include "geometry/io/uri.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/io/gltf_model.h"

namespace ofs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, not a glTF file");
  // A device or FIFO named *.glb (/dev/zero) would be read forever: regular files only, and
  // the size is checked before anything is read.
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  if (size > std::numeric_limits<unsigned int>::max()) throw Error(path + ": file is larger than 4 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path + ": read error");
  return bytes;
}

std::uint32_t u32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

GltfContainer parse_container(const std::string& path, const std::vector<unsigned char>& b) {
  GltfContainer c;
  if (b.size() < 4 || std::memcmp(b.data(), "glTF", 4) != 0) {
    c.json.assign(b.begin(), b.end());
    return c;
  }
  c.binary = true;
  const std::size_t size = b.size();
  if (size < 20) throw Error(path + ": truncated .glb (" + std::to_string(size) + " bytes, header needs 20)");
  if (u32(&b[4]) != 2) throw Error(path + ": GLB container version " + std::to_string(u32(&b[4])) + " (need 2)");
  const std::uint64_t length = u32(&b[8]);
  if (length > size)
    throw Error(path + ": truncated .glb (header says " + std::to_string(length) + " bytes, file has " +
                std::to_string(size) + ")");
  if (length < size)
    throw Error(path + ": .glb has " + std::to_string(size - length) + " bytes after the length its header gives");
  std::uint64_t at = 12;
  bool first = true;
  while (at < length) {
    if (length - at < 8)
      throw Error(path + ": truncated .glb (incomplete chunk header at byte " + std::to_string(at) + ")");
    const std::uint64_t chunk = u32(&b[at]);
    const std::uint32_t type = u32(&b[at + 4]);
    if (chunk > length - at - 8)
      throw Error(path + ": truncated .glb (chunk at byte " + std::to_string(at) + " claims " + std::to_string(chunk) +
                  " bytes, only " + std::to_string(length - at - 8) + " remain)");
    const unsigned char* data = &b[at + 8];
    if (first) {
      if (type != 0x4E4F534Au) throw Error(path + ": .glb does not start with a JSON chunk");
      c.json.assign(data, data + chunk);
    } else if (type == 0x004E4942u && !c.has_bin) {
      c.bin.assign(data, data + chunk);
      c.has_bin = true;
    }  // other chunk types are ignored, as the spec says
    first = false;
    at += 8 + chunk;
  }
  if (first) throw Error(path + ": .glb has no JSON chunk");
  return c;
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// Refuses URIs that leave the file's folder: absolute paths, schemes, and ".." components.
void check_uri(const std::string& path, const std::string& what, const std::string& uri) {
  const std::string d = uri_decode(uri);
  bool bad = d.empty() || d[0] == '/' || d[0] == '\\' || d.find(':') != std::string::npos;
  std::size_t start = 0;
  while (!bad && start <= d.size()) {
    std::size_t end = d.find_first_of("/\\", start);
    if (end == std::string::npos) end = d.size();
    if (d.compare(start, end - start, "..") == 0) bad = true;
    start = end + 1;
  }
  if (bad) throw Error(path + ": " + what + " uri '" + uri + "' is not a file inside the glTF file's folder (refused)");
}

bool material_only_extension(const std::string& e) {
  return e.rfind("KHR_materials_", 0) == 0 || e == "KHR_texture_transform" || e == "KHR_texture_basisu" ||
         e == "EXT_texture_webp" || e == "MSFT_texture_dds" || e == "KHR_lights_punctual";
}

// State for tinygltf's file-system callbacks: only files under `base` are visible, images are
// never read.
struct FsState {
  fs::path base;
  std::set<fs::path> images;
};

fs::path canonical_or_empty(const std::string& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::path() : c;
}

bool inside(const fs::path& base, const fs::path& p) {
  auto b = base.begin(), q = p.begin();
  for (; b != base.end(); ++b, ++q)
    if (q == p.end() || *b != *q) return false;
  return true;
}

bool fs_exists(const std::string& p, void* user) {
  auto* st = static_cast<FsState*>(user);
  fs::path c = canonical_or_empty(p);
  std::error_code ec;
  return !c.empty() && inside(st->base, c) && fs::is_regular_file(c, ec);
}
std::string fs_expand(const std::string& p, void*) { return p; }  // never wordexp() a URI
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void* user) {
  auto* st = static_cast<FsState*>(user);
  fs::path c = canonical_or_empty(p);
  if (c.empty() || !inside(st->base, c)) {
    if (err) *err = "outside the glTF file's folder";
    return false;
  }
  if (st->images.count(c)) {
    if (err) *err = "images are not read";
    return false;
  }
  std::ifstream in(c, std::ios::binary);
  if (!in) {
    if (err) *err = "cannot open";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed while loading";
  return false;
}
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;  // geometry only: textures are neither decoded nor needed
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// Checks the JSON document before tinygltf sees it: glTF version, required extensions, URIs,
// external buffer sizes. Adds notes; fills the image paths the loader must not read.
void pre_check(const std::string& path, const GltfContainer& c, Scene& scene, FsState& st) {
  json doc;
  try {
    doc = json::parse(c.json);
  } catch (const json::parse_error& e) {
    throw Error(path + ": not a glTF file (invalid JSON at byte " + std::to_string(e.byte) + ")");
  } catch (const json::exception& e) {
    throw Error(path + ": not a glTF file (invalid JSON: " + one_line(e.what()) + ")");
  }
  if (!doc.is_object() || !doc.contains("asset") || !doc["asset"].is_object())
    throw Error(path + ": not a glTF file (no \"asset\" object)");
  const json& ver = doc["asset"]["version"];
  if (!ver.is_string() || ver.get<std::string>().rfind("2.", 0) != 0)
    throw Error(path + ": glTF version " + (ver.is_string() ? ver.get<std::string>() : ver.dump()) +
                " is not supported (need 2.x)");
  if (doc.contains("extensionsRequired")) {
    const json& req = doc["extensionsRequired"];
    if (!req.is_array()) throw Error(path + ": extensionsRequired is not an array");
    std::string ignored;
    for (const json& e : req) {
      if (!e.is_string()) throw Error(path + ": extensionsRequired holds a non-string");
      std::string name = e.get<std::string>();
      if (material_only_extension(name)) {
        ignored += (ignored.empty() ? "" : ", ") + name;
        continue;
      }
      std::string why = name == "KHR_draco_mesh_compression" ? " (Draco-compressed geometry)"
                        : name == "EXT_meshopt_compression"  ? " (meshopt-compressed buffers)"
                        : name == "KHR_mesh_quantization"    ? " (quantized vertex positions)"
                        : name == "EXT_mesh_gpu_instancing"  ? " (instanced meshes)"
                                                             : " (unknown extension)";
      throw Error(path + ": required extension " + name + why + " changes geometry and is not supported");
    }
    if (!ignored.empty())
      scene.notes.push_back("required extensions ignored (they affect only materials, textures or lights): " + ignored);
  }
  auto list = [&](const char* key) -> const json* {
    if (!doc.contains(key)) return nullptr;
    if (!doc[key].is_array()) throw Error(path + ": \"" + key + "\" is not an array");
    return &doc[key];
  };
  if (const json* buffers = list("buffers")) {
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      const json& b = (*buffers)[i];
      const std::string what = "buffer " + std::to_string(i);
      if (!b.is_object() || !b.contains("byteLength") || !b["byteLength"].is_number_unsigned())
        throw Error(path + ": " + what + " has no valid byteLength");
      const std::uint64_t len = b["byteLength"].get<std::uint64_t>();
      if (len == 0) throw Error(path + ": " + what + " has byteLength 0 (the minimum is 1)");
      if (!b.contains("uri")) {
        if (!c.binary) throw Error(path + ": " + what + " has no uri");
        if (i != 0) throw Error(path + ": " + what + " has no uri (only buffer 0 may use the BIN chunk)");
        if (!c.has_bin) throw Error(path + ": " + what + " refers to a BIN chunk the .glb does not have");
        if (len > c.bin.size())
          throw Error(path + ": " + what + " byteLength " + std::to_string(len) + " is more than the BIN chunk's " +
                      std::to_string(c.bin.size()) + " bytes");
        continue;
      }
      if (!b["uri"].is_string()) throw Error(path + ": " + what + " uri is not a string");
      const std::string uri = b["uri"].get<std::string>();
      if (is_data_uri(uri)) {
        const std::size_t comma = uri.find(',');
        if (comma == std::string::npos || uri.rfind(";base64", comma) == std::string::npos)
          throw Error(path + ": " + what + " data URI is not base64");
        std::size_t n = uri.size() - comma - 1, pad = 0;
        for (std::size_t k = uri.size(); k > comma + 1 && uri[k - 1] == '=' && pad < 2; --k) ++pad;
        const std::uint64_t have = n / 4 * 3 - (n % 4 == 0 ? pad : 0) + (n % 4 > 1 ? n % 4 - 1 : 0);
        if (have < len)
          throw Error(path + ": " + what + " data URI holds " + std::to_string(have) +
                      " bytes, shorter than its byteLength " + std::to_string(len));
        continue;
      }
      check_uri(path, what, uri);
      fs::path file = st.base / uri_decode(uri);
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) throw Error(path + ": " + what + " file '" + uri + "' not found");
      const std::uint64_t have = fs::file_size(file, ec);
      if (have < len)
        throw Error(path + ": " + what + " file '" + uri + "' has " + std::to_string(have) +
                    " bytes, shorter than its byteLength " + std::to_string(len));
      if (have > len)
        throw Error(path + ": " + what + " file '" + uri + "' has " + std::to_string(have) +
                    " bytes, more than its byteLength " + std::to_string(len));
    }
  }
  // Node members tinygltf would silently drop when malformed (and so default them).
  if (const json* nodes = list("nodes")) {
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const json& n = (*nodes)[i];
      const std::string who = path + ": node " + std::to_string(i);
      if (!n.is_object()) throw Error(who + " is not an object");
      for (auto [key, size] :
           {std::pair<const char*, std::size_t>{"matrix", 16}, {"translation", 3}, {"rotation", 4}, {"scale", 3}}) {
        if (!n.contains(key)) continue;
        const json& v = n[key];
        if (!v.is_array() || v.size() != size)
          throw Error(who + " " + key + " is not an array of " + std::to_string(size) + " numbers");
        for (const json& x : v)
          if (!x.is_number()) throw Error(who + " " + key + " holds a non-number");
      }
      if (n.contains("matrix") && (n.contains("translation") || n.contains("rotation") || n.contains("scale")))
        throw Error(who + " has both a matrix and translation/rotation/scale");
      if (n.contains("children")) {
        if (!n["children"].is_array()) throw Error(who + " children is not an array");
        for (const json& x : n["children"])
          if (!x.is_number_unsigned() || x.get<std::uint64_t>() >= nodes->size())
            throw Error(who +
                        " has a child that is not a node index: " + (x.is_primitive() ? x.dump() : x.type_name()));
      }
      for (const char* key : {"mesh", "camera", "skin"})
        if (n.contains(key) && !n[key].is_number_unsigned())
          throw Error(who + " " + key +
                      " is not an index: " + (n[key].is_primitive() ? n[key].dump() : n[key].type_name()));
    }
  }
  if (const json* images = list("images")) {
    for (std::size_t i = 0; i < images->size(); ++i) {
      const json& im = (*images)[i];
      if (!im.is_object() || !im.contains("uri") || !im["uri"].is_string()) continue;
      const std::string uri = im["uri"].get<std::string>();
      if (is_data_uri(uri)) continue;
      check_uri(path, "image " + std::to_string(i), uri);
      fs::path c2 = canonical_or_empty((st.base / uri_decode(uri)).string());
      if (!c2.empty()) st.images.insert(c2);
    }
  }
}

}  // namespace

GltfContainer read_gltf_container(const std::string& path) { return parse_container(path, read_bytes(path)); }

glm::dmat4 gltf_local_matrix(const std::vector<double>& matrix, const std::vector<double>& translation,
                             const std::vector<double>& rotation, const std::vector<double>& scale) {
  if (matrix.size() == 16) return glm::make_mat4(matrix.data());
  glm::dmat4 m(1.0);
  if (translation.size() == 3) m = glm::translate(m, glm::dvec3(translation[0], translation[1], translation[2]));
  if (rotation.size() == 4) m = m * glm::mat4_cast(glm::dquat(rotation[3], rotation[0], rotation[1], rotation[2]));
  if (scale.size() == 3) m = glm::scale(m, glm::dvec3(scale[0], scale[1], scale[2]));
  return m;
}

Scene load_gltf(const std::string& path) {
  const std::vector<unsigned char> bytes = read_bytes(path);
  if (bytes.empty()) throw Error(path + ": file is empty");
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) throw Error(path + ": file is larger than 4 GiB");
  const GltfContainer c = parse_container(path, bytes);

  Scene scene;
  scene.source = path;
  FsState st;
  std::error_code ec;
  st.base = fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path(), ec);
  if (ec) throw Error(path + ": cannot resolve the file's folder (" + ec.message() + ")");
  pre_check(path, c, scene, st);

  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &st});
  loader.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    if (c.binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                       st.base.string());
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, c.json.data(), static_cast<unsigned int>(c.json.size()),
                                      st.base.string());
  } catch (const std::bad_alloc&) {
    throw Error(path + ": not a valid glTF file (sizes too large to load)");
  } catch (const std::exception& e) {  // tinygltf's own range checks (vector::at and the like)
    throw Error(path + ": not a valid glTF file (" + one_line(e.what()) + ")");
  }
  if (!ok || !err.empty()) {
    std::string first = err.substr(0, err.find('\n'));
    first = one_line(first.empty() ? "parse failed" : first);
    if (first.size() > 200) first = first.substr(0, 200) + "...";
    throw Error(path + ": not a valid glTF file (" + first + ")");
  }
  gltf_model_to_scene(path, model, scene);
  return scene;
}

}  // namespace ofs
