// Saving glTF: edit the original document's moved nodes (nlohmann::ordered_json keeps every
// other member and its order), or build a fresh document; write through mkstemp + rename.
#include "geometry/uri.h"
#include "geometry/gltf_save.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/gltf_load.h"

namespace ofs {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string base64(const unsigned char* data, std::size_t n) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    std::uint32_t v = std::uint32_t(data[i]) << 16;
    if (i + 1 < n) v |= std::uint32_t(data[i + 1]) << 8;
    if (i + 2 < n) v |= data[i + 2];
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < n ? t[(v >> 6) & 63] : '=';
    out += i + 2 < n ? t[v & 63] : '=';
  }
  return out;
}

std::string data_uri(const std::string& mime, const unsigned char* data, std::size_t n) {
  return "data:" + mime + ";base64," + base64(data, n);
}


std::vector<unsigned char> read_file(const fs::path& p, const std::string& who) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(who + ": cannot read '" + p.string() + "'");
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<double> numbers(const ojson& node, const char* key, const std::string& who) {
  std::vector<double> v;
  if (!node.contains(key)) return v;
  if (!node[key].is_array()) throw Error(who + ": \"" + key + "\" is not an array");
  for (const auto& x : node[key]) {
    if (!x.is_number()) throw Error(who + ": \"" + key + "\" holds a non-number");
    v.push_back(x.get<double>());
  }
  return v;
}

std::string glb_bytes(std::string json, const std::vector<unsigned char>* bin) {
  while (json.size() % 4) json += ' ';
  std::string out;
  auto put32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  std::size_t bin_len = bin ? (bin->size() + 3) / 4 * 4 : 0;
  std::uint64_t total = 12 + 8 + json.size() + (bin ? 8 + bin_len : 0);
  if (total > 0xffffffffull) throw Error("the .glb would be larger than 4 GiB");
  out.reserve(total);
  out += "glTF";
  put32(2);
  put32(static_cast<std::uint32_t>(total));
  put32(static_cast<std::uint32_t>(json.size()));
  put32(0x4E4F534Au);
  out += json;
  if (bin) {
    put32(static_cast<std::uint32_t>(bin_len));
    put32(0x004E4942u);
    out.append(reinterpret_cast<const char*>(bin->data()), bin->size());
    out.append(bin_len - bin->size(), '\0');
  }
  return out;
}

// The original document with the moved nodes edited; see gltf_save.h.
std::string edit_original(const Scene& scene, const std::string& out, bool out_glb) {
  const std::string& src = scene.source;
  GltfContainer c = read_gltf_container(src);
  ojson doc;
  try {
    doc = ojson::parse(c.json);
  } catch (const ojson::exception&) {
    throw Error(src + ": not a glTF file any more (invalid JSON)");
  }
  if (!doc.is_object()) throw Error(src + ": not a glTF file any more");
  const bool had_nodes = doc.contains("nodes");
  if (had_nodes && !doc["nodes"].is_array()) throw Error(src + ": \"nodes\" is not an array");
  ojson& nodes = doc["nodes"];
  if (!had_nodes) nodes = ojson::array();
  const std::size_t nn = nodes.size();
  std::vector<int> parent(nn, -1);
  for (std::size_t i = 0; i < nn; ++i)
    if (nodes[i].contains("children") && nodes[i]["children"].is_array())
      for (const auto& ch : nodes[i]["children"]) {
        if (!ch.is_number_unsigned() || ch.get<std::size_t>() >= nn || parent[ch.get<std::size_t>()] != -1)
          throw Error(src + ": node " + std::to_string(i) + " has a bad child index");
        parent[ch.get<std::size_t>()] = static_cast<int>(i);
      }
  auto local = [&](std::size_t i) {
    const std::string who = src + ": node " + std::to_string(i);
    return gltf_local_matrix(numbers(nodes[i], "matrix", who), numbers(nodes[i], "translation", who),
                             numbers(nodes[i], "rotation", who), numbers(nodes[i], "scale", who));
  };
  // Parents before children, without recursion (hierarchies may be deep): breadth first from
  // the roots. Nodes on a cycle are never reached.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < nn; ++i)
    if (parent[i] < 0) order.push_back(i);
  for (std::size_t k = 0; k < order.size(); ++k)
    if (nodes[order[k]].contains("children"))
      for (const auto& ch : nodes[order[k]]["children"]) order.push_back(ch.get<std::size_t>());

  // Wanted world-space delta per node: a part's translation, else inherited from the parent.
  std::vector<int> part_of(nn, -1);
  for (std::size_t k = 0; k < scene.parts.size(); ++k) {
    const Part& p = scene.parts[k];
    if (p.gltf_node < 0 || static_cast<std::size_t>(p.gltf_node) >= nn)
      throw Error(out + ": part '" + p.name + "' has no node in " + src + "; cannot save into that document");
    part_of[p.gltf_node] = static_cast<int>(k);
  }
  std::vector<glm::dmat4> world(nn, glm::dmat4(1.0));  // original world matrices
  std::vector<glm::dvec3> applied(nn, glm::dvec3(0.0));  // world delta the saved file gives a node
  std::vector<char> reached(nn, 0);
  for (std::size_t i : order) {
    reached[i] = 1;
    const glm::dmat4 pw = parent[i] < 0 ? glm::dmat4(1.0) : world[parent[i]];
    world[i] = pw * local(i);  // before node i is edited
    const glm::dvec3 from_parent = parent[i] < 0 ? glm::dvec3(0.0) : applied[parent[i]];
    const glm::dvec3 want = part_of[i] >= 0 ? scene.parts[part_of[i]].translation : from_parent;
    applied[i] = want;
    if (want == from_parent) continue;
    const glm::dmat3 plin(pw);
    if (!(std::abs(glm::determinant(plin)) > 0.0))
      throw Error(out + ": node " + std::to_string(i) + "'s parent transform is singular; cannot move it");
    const glm::dvec3 d = glm::inverse(plin) * (want - from_parent);
    ojson& node = nodes[i];
    if (node.contains("matrix")) {
      if (numbers(node, "matrix", src + ": node " + std::to_string(i)).size() != 16)
        throw Error(src + ": node " + std::to_string(i) + " matrix does not have 16 numbers");
      for (int k = 0; k < 3; ++k) node["matrix"][12 + k] = node["matrix"][12 + k].get<double>() + d[k];
    } else {
      std::vector<double> t = numbers(node, "translation", src + ": node " + std::to_string(i));
      if (t.size() != 3) t = {0.0, 0.0, 0.0};
      node["translation"] = ojson::array({t[0] + d.x, t[1] + d.y, t[2] + d.z});
    }
  }
  for (std::size_t k = 0; k < scene.parts.size(); ++k)
    if (!reached[scene.parts[k].gltf_node])
      throw Error(src + ": node " + std::to_string(scene.parts[k].gltf_node) + " is on a cycle of the hierarchy");

  // Buffers and images; see gltf_save.h for the rules.
  std::error_code ec;
  const fs::path src_dir = fs::weakly_canonical(fs::absolute(fs::path(src)).parent_path(), ec);
  const fs::path out_dir = fs::weakly_canonical(fs::absolute(fs::path(out)).parent_path(), ec);
  const bool same_folder = !ec && src_dir == out_dir;
  auto embed = [&](ojson& item, const std::string& mime) {
    const std::string uri = item["uri"].get<std::string>();
    std::vector<unsigned char> bytes = read_file(src_dir / uri_decode(uri), src);
    if (item.contains("byteLength") && item["byteLength"].is_number_unsigned() &&
        item["byteLength"].get<std::size_t>() < bytes.size())
      bytes.resize(item["byteLength"].get<std::size_t>());
    item["uri"] = data_uri(mime, bytes.data(), bytes.size());
  };
  auto external = [](const ojson& item) {
    return item.is_object() && item.contains("uri") && item["uri"].is_string() &&
           item["uri"].get<std::string>().rfind("data:", 0) != 0;
  };
  bool bin_used = false;
  if (doc.contains("buffers") && doc["buffers"].is_array()) {
    for (auto& b : doc["buffers"]) {
      if (!b.is_object()) continue;
      if (!b.contains("uri")) {
        if (out_glb && c.binary) {
          bin_used = true;
        } else {
          std::size_t len = b.contains("byteLength") && b["byteLength"].is_number_unsigned()
                                ? std::min(b["byteLength"].get<std::size_t>(), c.bin.size())
                                : c.bin.size();
          b["uri"] = data_uri("application/octet-stream", c.bin.data(), len);
        }
      } else if (external(b) && !same_folder) {
        embed(b, "application/octet-stream");
      }
    }
  }
  if (!same_folder && doc.contains("images") && doc["images"].is_array()) {
    for (auto& im : doc["images"]) {
      if (!external(im)) continue;
      const std::string e = lower_extension(uri_decode(im["uri"].get<std::string>()));
      embed(im, e == ".png" ? "image/png" : (e == ".jpg" || e == ".jpeg") ? "image/jpeg" : e == ".webp" ? "image/webp"
                                                                                         : "application/octet-stream");
    }
  }
  if (!had_nodes) doc.erase("nodes");  // never add a member the file did not have
  if (!out_glb) return doc.dump(2) + "\n";
  return glb_bytes(doc.dump(), bin_used || (c.binary && c.has_bin) ? &c.bin : nullptr);
}

// A new document for scenes without a glTF origin; see gltf_save.h.
std::string fresh_document(const Scene& scene, bool out_glb) {
  ojson doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "ofs"}};
  doc["scene"] = 0;
  std::vector<unsigned char> bin;
  auto append = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    bin.insert(bin.end(), b, b + n);
  };
  ojson nodes = ojson::array(), meshes = ojson::array(), accessors = ojson::array(), views = ojson::array();
  ojson roots = ojson::array();
  for (const Part& p : scene.parts) {
    ojson node;
    node["name"] = p.name;
    if (p.transform == glm::dmat4(1.0)) {
      if (p.translation != glm::dvec3(0.0)) node["translation"] = {p.translation.x, p.translation.y, p.translation.z};
    } else {
      glm::dmat4 m = p.transform;
      m[3] += glm::dvec4(p.translation, 0.0);
      ojson arr = ojson::array();
      for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) arr.push_back(m[col][row]);
      node["matrix"] = arr;
    }
    if (!p.mesh.triangles.empty()) {
      float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      const std::size_t pos_at = bin.size();
      for (const auto& v : p.mesh.vertices) {
        if (!(glm::all(glm::lessThan(glm::abs(v), glm::dvec3(3.0e38)))))
          throw Error("part '" + p.name + "' has a vertex outside float range; glTF cannot store it");
        float f[3] = {float(v.x), float(v.y), float(v.z)};
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], f[k]), hi[k] = std::max(hi[k], f[k]);
        append(f, sizeof f);
      }
      const std::size_t idx_at = bin.size();
      for (const auto& t : p.mesh.triangles) {
        std::uint32_t i[3] = {t.x, t.y, t.z};
        append(i, sizeof i);
      }
      const std::size_t idx_end = bin.size();
      while (bin.size() % 8) bin.push_back(0);
      const std::size_t f64_at = bin.size();
      for (const auto& v : p.mesh.vertices) {
        double d[3] = {v.x, v.y, v.z};
        append(d, sizeof d);
      }
      const std::size_t a = accessors.size();
      views.push_back({{"buffer", 0}, {"byteOffset", pos_at}, {"byteLength", idx_at - pos_at}, {"target", 34962}});
      views.push_back({{"buffer", 0}, {"byteOffset", idx_at}, {"byteLength", idx_end - idx_at}, {"target", 34963}});
      accessors.push_back({{"bufferView", views.size() - 2}, {"componentType", 5126}, {"count", p.mesh.vertices.size()},
                           {"type", "VEC3"}, {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}});
      accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5125},
                           {"count", p.mesh.triangles.size() * 3}, {"type", "SCALAR"}});
      views.push_back({{"buffer", 0}, {"byteOffset", f64_at}, {"byteLength", bin.size() - f64_at}});
      ojson prim = {{"attributes", {{"POSITION", a}}}, {"indices", a + 1}, {"mode", 4},
                    {"extras", {{"ofs_positions_f64", {{"bufferView", views.size() - 1}}}}}};
      meshes.push_back({{"name", p.name}, {"primitives", ojson::array({prim})}});
      node["mesh"] = meshes.size() - 1;
    }
    roots.push_back(nodes.size());
    nodes.push_back(node);
  }
  ojson cameras = ojson::array();
  for (const Camera& cam : scene.cameras) {
    const glm::dmat4 m = glm::inverse(cam.view());
    ojson arr = ojson::array();
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row) arr.push_back(m[col][row]);
    ojson persp = {{"yfov", cam.fov_deg * 3.14159265358979323846 / 180.0}, {"znear", cam.znear}, {"zfar", cam.zfar}};
    cameras.push_back({{"name", cam.name}, {"type", "perspective"}, {"perspective", persp}});
    roots.push_back(nodes.size());
    nodes.push_back({{"name", cam.name.empty() ? "camera_" + std::to_string(cameras.size() - 1) : cam.name},
                     {"camera", cameras.size() - 1}, {"matrix", arr}});
  }
  doc["scenes"] = ojson::array({{{"nodes", roots}}});
  doc["nodes"] = nodes;
  if (!meshes.empty()) {
    doc["meshes"] = meshes;
    doc["accessors"] = accessors;
    doc["bufferViews"] = views;
    ojson buffer = {{"byteLength", bin.size()}};
    if (!out_glb) buffer["uri"] = data_uri("application/octet-stream", bin.data(), bin.size());
    doc["buffers"] = ojson::array({buffer});
  }
  if (!cameras.empty()) doc["cameras"] = cameras;
  if (!out_glb) return doc.dump(2) + "\n";
  return glb_bytes(doc.dump(), meshes.empty() ? nullptr : &bin);
}

// Writes bytes to a temporary file beside `out`, fsyncs it and renames it over `out`.
void atomic_write(const std::string& out, const std::string& bytes) {
  std::string tmpl = out + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw Error(out + ": cannot save (" + std::strerror(errno) + ")");
  const std::string tmp(name.data());
  auto fail = [&](const char* what, int err) {
    ::unlink(tmp.c_str());
    throw Error(out + ": cannot save (" + what + ": " + std::strerror(err) + ")");
  };
  struct stat st;
  mode_t mode = 0644;
  if (::stat(out.c_str(), &st) == 0 && S_ISREG(st.st_mode)) mode = st.st_mode & 07777;
  ::fchmod(fd, mode);
  std::size_t at = 0;
  while (at < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int e = errno;
      ::close(fd);
      fail("write", e);
    }
    at += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    fail("fsync", e);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(tmp.c_str(), out.c_str()) != 0) fail("rename", errno);
  std::string dir = fs::path(out).parent_path().string();
  int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

void save_gltf(const Scene& scene, const std::string& out_path) {
  const std::string ext = lower_extension(out_path);
  if (ext != ".gltf" && ext != ".glb")
    throw Error(out_path + ": cannot save as '" + ext + "' (use .gltf or .glb)");
  const std::string src_ext = lower_extension(scene.source);
  const bool from_gltf = scene.source.rfind("builtin:", 0) != 0 && (src_ext == ".gltf" || src_ext == ".glb");
  std::string bytes;
  try {
    bytes = from_gltf ? edit_original(scene, out_path, ext == ".glb") : fresh_document(scene, ext == ".glb");
  } catch (const ojson::exception& e) {
    throw Error(scene.source + ": cannot re-read the document (" + std::string(e.what()) + ")");
  }
  atomic_write(out_path, bytes);
}

}  // namespace ofs
