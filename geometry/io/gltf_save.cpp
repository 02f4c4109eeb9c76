// Saving glTF: edit the original document's moved nodes (nlohmann::ordered_json keeps every
// other member and its order), or build a fresh document; write through mkstemp + rename.
#include "geometry/io/gltf_save.h"
#include "geometry/io/uri.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/io/gltf_load.h"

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

// A node's local matrix written back into it, in the node's own form where that holds it:
// `matrix` nodes get the 16 numbers; TRS nodes get translation, rotation (a unit quaternion)
// and scale (the original scale values kept where the new ones match them to 1e-12) when
// those reproduce `m` to 1e-12 (relative), else, unless an animation drives the node, the 16
// numbers as `matrix` (a parent that is not quite a rotation, say a non-unit quaternion,
// leaves a trace of shear that TRS cannot hold). Throws when `m` is far from any
// translation * rotation * scale (a turn under a non-uniformly scaled parent shears the
// child), or when an animated node would need a matrix.
void write_local(ojson& node, const glm::dmat4& m, bool animated, const std::string& who) {
  auto write_matrix = [&] {
    ojson arr = ojson::array();
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row) arr.push_back(m[col][row]);
    for (const char* k : {"translation", "rotation", "scale"}) node.erase(k);
    node["matrix"] = arr;
  };
  std::vector<double> s0 = numbers(node, "scale", who);
  const bool had_scale = s0.size() == 3, had_rotation = node.contains("rotation");
  if (!had_scale) s0 = {1.0, 1.0, 1.0};
  glm::dvec3 s(1.0);
  glm::dmat3 r(1.0);
  double size = 0.0;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 c(m[k]);
    const double len = glm::length(c);
    size = std::max(size, len);
    s[k] = std::abs(len - std::abs(s0[k])) <= 1e-12 * std::max(1.0, std::abs(s0[k])) ? s0[k] : (s0[k] < 0 ? -len : len);
    if (!(std::abs(s[k]) > 0.0)) throw Error(who + ": the new transform is singular; cannot write it");
    r[k] = c / s[k];
  }
  if (glm::determinant(r) < 0.0) s.x = -s.x, r[0] = -r[0];
  const glm::dmat3 e = glm::transpose(r) * r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(e[i][j] - (i == j ? 1.0 : 0.0)) > 1e-6)
        throw Error(who +
                    ": the new transform is not translation * rotation * scale (a turn under a "
                    "non-uniformly scaled parent would shear it); cannot write it as a glTF node");
  if (node.contains("matrix")) return write_matrix();
  // Rotation matrix -> unit quaternion (Shepperd: from the largest of w, x, y, z).
  const double tr = r[0][0] + r[1][1] + r[2][2];
  double q[4];  // x, y, z, w
  if (tr > 0.0) {
    const double k = 0.5 / std::sqrt(tr + 1.0);
    q[3] = 0.25 / k, q[0] = (r[1][2] - r[2][1]) * k, q[1] = (r[2][0] - r[0][2]) * k, q[2] = (r[0][1] - r[1][0]) * k;
  } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
    const double k = 0.5 / std::sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]);
    q[0] = 0.25 / k, q[3] = (r[1][2] - r[2][1]) * k, q[1] = (r[1][0] + r[0][1]) * k, q[2] = (r[2][0] + r[0][2]) * k;
  } else if (r[1][1] >= r[2][2]) {
    const double k = 0.5 / std::sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]);
    q[1] = 0.25 / k, q[3] = (r[2][0] - r[0][2]) * k, q[0] = (r[1][0] + r[0][1]) * k, q[2] = (r[2][1] + r[1][2]) * k;
  } else {
    const double k = 0.5 / std::sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]);
    q[2] = 0.25 / k, q[3] = (r[0][1] - r[1][0]) * k, q[0] = (r[2][0] + r[0][2]) * k, q[1] = (r[2][1] + r[1][2]) * k;
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= n;
  if (q[3] < 0.0)
    for (double& x : q) x = -x;
  const std::vector<double> t = {m[3][0], m[3][1], m[3][2]}, rot = {q[0], q[1], q[2], q[3]}, sc = {s.x, s.y, s.z};
  const glm::dmat4 back = gltf_local_matrix({}, t, rot, sc);
  double worst = 0.0;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) worst = std::max(worst, std::abs(back[col][row] - m[col][row]));
  if (worst > 1e-12 * size) {
    if (animated)
      throw Error(who +
                  ": an animated node's new transform is not exactly translation * rotation * scale; "
                  "cannot write it");
    return write_matrix();
  }
  node["translation"] = ojson::array({t[0], t[1], t[2]});
  if (had_rotation || !(q[0] == 0.0 && q[1] == 0.0 && q[2] == 0.0))
    node["rotation"] = ojson::array({q[0], q[1], q[2], q[3]});
  if (had_scale || s != glm::dvec3(1.0)) node["scale"] = ojson::array({s.x, s.y, s.z});
}

// The original document `c` (read from scene.source) with the moved and turned nodes edited;
// see gltf_save.h.
// The mates of part `name` (geometry/mate.h) as the node's extras.ofs_mates: kind, other, axis,
// point, clearance, and for a planar mate its two faces. None: the key is removed (and extras,
// if nothing else is in it), so that a mate released by a drag leaves the file.
void put_mates(ojson& node, const Scene& scene, const std::string& name) {
  ojson list = ojson::array();
  for (std::size_t i : mates_of(scene.mates, name)) {
    const Mate& m = scene.mates[i];
    ojson e = {{"kind", to_string(m.kind)},
               {"other", m.other},
               {"axis", {m.axis.x, m.axis.y, m.axis.z}},
               {"point", {m.point.x, m.point.y, m.point.z}},
               {"clearance", m.clearance}};
    if (m.kind == MateKind::Planar) e["faces"] = {m.part_face, m.other_face};
    list.push_back(e);
  }
  if (!list.empty()) {
    if (!node.contains("extras") || !node["extras"].is_object()) node["extras"] = ojson::object();
    node["extras"]["ofs_mates"] = list;
  } else if (node.contains("extras") && node["extras"].is_object() && node["extras"].contains("ofs_mates")) {
    node["extras"].erase("ofs_mates");
    if (node["extras"].empty()) node.erase("extras");
  }
}

std::string edit_original(const Scene& scene, const GltfContainer& c, const std::string& out, bool out_glb) {
  const std::string& src = scene.source;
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

  std::vector<char> animated(nn, 0);  // a channel targets the node: it must stay TRS
  if (doc.contains("animations") && doc["animations"].is_array())
    for (const auto& a : doc["animations"])
      if (a.is_object() && a.contains("channels") && a["channels"].is_array())
        for (const auto& ch : a["channels"])
          if (ch.is_object() && ch.contains("target") && ch["target"].is_object() && ch["target"].contains("node") &&
              ch["target"]["node"].is_number_unsigned() && ch["target"]["node"].get<std::size_t>() < nn)
            animated[ch["target"]["node"].get<std::size_t>()] = 1;
  std::vector<int> part_of(nn, -1);
  for (std::size_t k = 0; k < scene.parts.size(); ++k) {
    const Part& p = scene.parts[k];
    if (p.gltf_node < 0 || static_cast<std::size_t>(p.gltf_node) >= nn)
      throw Error(out + ": part '" + p.name + "' has no node in " + src + "; cannot save into that document");
    part_of[p.gltf_node] = static_cast<int>(k);
  }
  // Per node, the world pose the saved file gives it: while only translations are involved,
  // the original world matrix plus a world delta `applied` (the exact path of plain moves);
  // once a part is turned (its transform differs from the node's original world matrix), or
  // below such a part, a full matrix `turned_world`.
  std::vector<glm::dmat4> world(nn, glm::dmat4(1.0));  // original world matrices
  std::vector<glm::dvec3> applied(nn, glm::dvec3(0.0));
  std::vector<char> turned(nn, 0), reached(nn, 0);
  std::vector<glm::dmat4> turned_world(nn, glm::dmat4(1.0));
  for (std::size_t i : order) {
    reached[i] = 1;
    const std::string who = src + ": node " + std::to_string(i);
    const int pi = parent[i];
    const glm::dmat4 pw = pi < 0 ? glm::dmat4(1.0) : world[pi];
    const glm::dmat4 li = local(i);
    world[i] = pw * li;  // before node i is edited
    const Part* part = part_of[i] >= 0 ? &scene.parts[part_of[i]] : nullptr;
    const bool parent_turned = pi >= 0 && turned[pi];
    const bool part_turned = part && part->transform != world[i];
    if (!parent_turned && !part_turned) {
      const glm::dvec3 from_parent = pi < 0 ? glm::dvec3(0.0) : applied[pi];
      const glm::dvec3 want = part ? part->translation : from_parent;
      applied[i] = want;
      if (want == from_parent) continue;
      const glm::dmat3 plin(pw);
      if (!(std::abs(glm::determinant(plin)) > 0.0))
        throw Error(out + ": node " + std::to_string(i) + "'s parent transform is singular; cannot move it");
      const glm::dvec3 d = glm::inverse(plin) * (want - from_parent);
      ojson& node = nodes[i];
      if (node.contains("matrix")) {
        if (numbers(node, "matrix", who).size() != 16) throw Error(who + " matrix does not have 16 numbers");
        for (int k = 0; k < 3; ++k) node["matrix"][12 + k] = node["matrix"][12 + k].get<double>() + d[k];
      } else {
        std::vector<double> t = numbers(node, "translation", who);
        if (t.size() != 3) t = {0.0, 0.0, 0.0};
        node["translation"] = ojson::array({t[0] + d.x, t[1] + d.y, t[2] + d.z});
      }
      continue;
    }
    // The full path: the parent's new world, then this node's.
    glm::dmat4 pw_new = pw;
    if (parent_turned) {
      pw_new = turned_world[pi];
    } else if (pi >= 0) {
      pw_new[3] += glm::dvec4(applied[pi], 0.0);
    }
    turned[i] = 1;
    if (!part) {  // moves and turns with its parent
      turned_world[i] = pw_new * li;
      continue;
    }
    glm::dmat4 target = part->transform;
    target[3] += glm::dvec4(part->translation, 0.0);
    turned_world[i] = target;
    if (const std::size_t mn = numbers(nodes[i], "matrix", who).size(); mn != 0 && mn != 16)
      throw Error(who + " matrix does not have 16 numbers");
    if (pi < 0) {
      write_local(nodes[i], target, animated[i], who);
    } else {
      if (!(std::abs(glm::determinant(glm::dmat3(pw_new))) > 0.0))
        throw Error(out + ": node " + std::to_string(i) + "'s parent transform is singular; cannot turn it");
      write_local(nodes[i], glm::inverse(pw_new) * target, animated[i], who);
    }
  }
  for (std::size_t k = 0; k < scene.parts.size(); ++k)
    if (!reached[scene.parts[k].gltf_node])
      throw Error(src + ": node " + std::to_string(scene.parts[k].gltf_node) + " is on a cycle of the hierarchy");
  for (std::size_t i = 0; i < nn; ++i)
    if (part_of[i] >= 0) put_mates(nodes[i], scene, scene.parts[part_of[i]].name);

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
      embed(im, e == ".png"                     ? "image/png"
                : (e == ".jpg" || e == ".jpeg") ? "image/jpeg"
                : e == ".webp"                  ? "image/webp"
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
    put_mates(node, scene, p.name);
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
      accessors.push_back({{"bufferView", views.size() - 2},
                           {"componentType", 5126},
                           {"count", p.mesh.vertices.size()},
                           {"type", "VEC3"},
                           {"min", {lo[0], lo[1], lo[2]}},
                           {"max", {hi[0], hi[1], hi[2]}}});
      accessors.push_back({{"bufferView", views.size() - 1},
                           {"componentType", 5125},
                           {"count", p.mesh.triangles.size() * 3},
                           {"type", "SCALAR"}});
      views.push_back({{"buffer", 0}, {"byteOffset", f64_at}, {"byteLength", bin.size() - f64_at}});
      ojson prim = {{"attributes", {{"POSITION", a}}},
                    {"indices", a + 1},
                    {"mode", 4},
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
                     {"camera", cameras.size() - 1},
                     {"matrix", arr}});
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

void save_gltf(const Scene& scene, const std::string& out_path, const GltfContainer* original) {
  const std::string ext = lower_extension(out_path);
  if (ext != ".gltf" && ext != ".glb") throw Error(out_path + ": cannot save as '" + ext + "' (use .gltf or .glb)");
  const std::string src_ext = lower_extension(scene.source);
  const bool from_gltf = scene.source.rfind("builtin:", 0) != 0 && (src_ext == ".gltf" || src_ext == ".glb");
  std::string bytes;
  try {
    if (from_gltf) {
      std::optional<GltfContainer> reread;
      if (!original) reread = read_gltf_container(scene.source);
      bytes = edit_original(scene, original ? *original : *reread, out_path, ext == ".glb");
    } else {
      bytes = fresh_document(scene, ext == ".glb");
    }
  } catch (const ojson::exception& e) {
    throw Error(scene.source + ": cannot re-read the document (" + std::string(e.what()) + ")");
  }
  atomic_write(out_path, bytes);
}

}  // namespace ofs
