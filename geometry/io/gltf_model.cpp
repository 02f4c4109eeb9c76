// Parsed glTF model -> scene parts and cameras. Every index, offset, stride and count is checked
// against what it refers to before any byte is read; tinygltf itself checks none of them.
#include "geometry/io/gltf_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/error.h"
#include "geometry/io/gltf_load.h"

namespace ofs {
namespace {

struct AccessorView {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  int component = 0;  // glTF componentType
};

class Converter {
 public:
  Converter(const std::string& path, const tinygltf::Model& m, Scene& s) : path_(path), m_(m), scene_(s) {}
  void run();

 private:
  [[noreturn]] void fail(const std::string& msg) const { throw Error(path_ + ": " + msg); }
  template <class V>
  void check_index(int i, const V& v, const std::string& who, const char* kind) const {
    if (i < 0 || static_cast<std::size_t>(i) >= v.size())
      fail(who + " refers to " + kind + " " + std::to_string(i) + ", but the file has " + std::to_string(v.size()));
  }
  AccessorView view(int index, const std::string& who) const;
  std::size_t triangles_in(const tinygltf::Mesh& mesh) const;
  void add_primitive(const tinygltf::Primitive& p, const std::string& who, Mesh& mesh);
  void use_double_positions(const tinygltf::Primitive& p, const std::string& who, Mesh& mesh, std::size_t base);
  void add_camera(int node, const glm::dmat4& world);
  void read_mates(const tinygltf::Node& n, const std::string& part, const std::string& who);
  glm::dmat4 local(int node) const;

  const std::string& path_;
  const tinygltf::Model& m_;
  Scene& scene_;
  // A small file can make many nodes instance one big mesh; each part owns its copy, so the
  // total is capped (face ids are 32-bit anyway).
  static constexpr std::size_t kMaxTriangles = 50'000'000;
  std::size_t skipped_points_ = 0, skipped_lines_ = 0, empty_triangle_prims_ = 0, total_triangles_ = 0;
  std::vector<glm::dmat4> camera_world_;
  std::vector<int> camera_node_;
};

// The node's mates (extras.ofs_mates, as geometry/io/gltf_save.cpp writes them), checked: a
// malformed entry fails the load with one line naming the node and the field.
void Converter::read_mates(const tinygltf::Node& n, const std::string& part, const std::string& who) {
  if (!n.extras.IsObject() || !n.extras.Has("ofs_mates")) return;
  const tinygltf::Value& list = n.extras.Get("ofs_mates");
  if (!list.IsArray()) fail(who + ": extras.ofs_mates is not an array");
  for (std::size_t i = 0; i < list.ArrayLen(); ++i) {
    const tinygltf::Value& e = list.Get(static_cast<int>(i));
    const std::string w = who + ": extras.ofs_mates[" + std::to_string(i) + "]";
    if (!e.IsObject()) fail(w + " is not an object");
    auto text = [&](const char* key) {
      if (!e.Has(key) || !e.Get(key).IsString()) fail(w + "." + key + " is not a string");
      return e.Get(key).Get<std::string>();
    };
    auto number = [&](const tinygltf::Value& v, const std::string& what) {
      if (!v.IsNumber()) fail(w + "." + what + " is not a number");
      const double d = v.GetNumberAsDouble();
      if (!std::isfinite(d)) fail(w + "." + what + " is not finite");
      return d;
    };
    auto vec3 = [&](const char* key) {
      if (!e.Has(key) || !e.Get(key).IsArray() || e.Get(key).ArrayLen() != 3) fail(w + "." + key + " is not 3 numbers");
      const tinygltf::Value& a = e.Get(key);
      return glm::dvec3(number(a.Get(0), key), number(a.Get(1), key), number(a.Get(2), key));
    };
    Mate m;
    m.part = part;
    const std::string kind = text("kind");
    if (kind == "axial")
      m.kind = MateKind::Axial;
    else if (kind == "planar")
      m.kind = MateKind::Planar;
    else if (kind == "pocket")
      m.kind = MateKind::Pocket;
    else
      fail(w + ".kind '" + kind + "' is not axial, planar or pocket");
    m.other = text("other");
    m.axis = vec3("axis");
    m.point = vec3("point");
    if (!e.Has("clearance")) fail(w + ".clearance is missing");
    m.clearance = number(e.Get("clearance"), "clearance");
    if (m.kind == MateKind::Planar) {
      if (!e.Has("faces") || !e.Get("faces").IsArray() || e.Get("faces").ArrayLen() != 2)
        fail(w + ".faces is not 2 face indices");
      const double a = number(e.Get("faces").Get(0), "faces"), b = number(e.Get("faces").Get(1), "faces");
      if (!(a >= 0 && b >= 0 && a == std::floor(a) && b == std::floor(b) && a < 4294967296.0 && b < 4294967296.0))
        fail(w + ".faces is not 2 face indices");
      m.part_face = static_cast<std::uint32_t>(a), m.other_face = static_cast<std::uint32_t>(b);
    }
    if (m.kind != MateKind::Pocket && !(std::abs(glm::length(m.axis) - 1.0) <= 1e-9))
      fail(w + ".axis is not a unit vector");
    scene_.mates.push_back(m);
  }
}

// The triangle count a mesh will produce, from the accessors' counts alone (ranges are checked
// later, when it is converted).
std::size_t Converter::triangles_in(const tinygltf::Mesh& mesh) const {
  std::size_t total = 0;
  for (const tinygltf::Primitive& p : mesh.primitives) {
    if (p.mode < TINYGLTF_MODE_TRIANGLES || p.mode > TINYGLTF_MODE_TRIANGLE_FAN) continue;
    int a = p.indices;
    if (a < 0) {
      auto it = p.attributes.find("POSITION");
      a = it == p.attributes.end() ? -1 : it->second;
    }
    if (a < 0 || static_cast<std::size_t>(a) >= m_.accessors.size()) continue;
    const std::size_t n = m_.accessors[a].count;
    total += p.mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : n >= 3 ? n - 2 : 0;
  }
  return total;
}

AccessorView Converter::view(int index, const std::string& who) const {
  check_index(index, m_.accessors, who, "accessor");
  const tinygltf::Accessor& a = m_.accessors[index];
  const std::string name = "accessor " + std::to_string(index) + " (" + who + ")";
  if (a.sparse.isSparse) fail(name + " is sparse; sparse accessors are not supported");
  const int csize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  const int ncomp = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (csize <= 0) fail(name + " has an invalid componentType " + std::to_string(a.componentType));
  if (ncomp <= 0) fail(name + " has an invalid type");
  AccessorView v;
  v.component = a.componentType;
  v.count = a.count;
  if (a.count == 0) return v;
  if (a.bufferView < 0) fail(name + " has no bufferView (all zeros); not usable as geometry");
  check_index(a.bufferView, m_.bufferViews, name, "bufferView");
  const tinygltf::BufferView& bv = m_.bufferViews[a.bufferView];
  const std::string bvname = "bufferView " + std::to_string(a.bufferView);
  check_index(bv.buffer, m_.buffers, bvname, "buffer");
  const std::size_t bufsize = m_.buffers[bv.buffer].data.size();
  if (bv.byteOffset > bufsize || bv.byteLength > bufsize - bv.byteOffset)
    fail(bvname + " (offset " + std::to_string(bv.byteOffset) + ", length " + std::to_string(bv.byteLength) +
         ") is outside buffer " + std::to_string(bv.buffer) + " (" + std::to_string(bufsize) + " bytes)");
  const std::size_t elem = static_cast<std::size_t>(csize) * static_cast<std::size_t>(ncomp);
  const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem)
    fail(bvname + " byteStride " + std::to_string(stride) + " is smaller than " + name + "'s element size " +
         std::to_string(elem));
  if (a.byteOffset > bv.byteLength || bv.byteLength - a.byteOffset < elem ||
      a.count - 1 > (bv.byteLength - a.byteOffset - elem) / stride)
    fail(name + " (offset " + std::to_string(a.byteOffset) + ", count " + std::to_string(a.count) + ", stride " +
         std::to_string(stride) + ") reaches past the end of " + bvname + " (" + std::to_string(bv.byteLength) +
         " bytes)");
  v.data = m_.buffers[bv.buffer].data.data() + bv.byteOffset + a.byteOffset;
  v.stride = stride;
  return v;
}

void Converter::add_primitive(const tinygltf::Primitive& p, const std::string& who, Mesh& mesh) {
  auto pos_it = p.attributes.find("POSITION");
  if (pos_it == p.attributes.end()) fail(who + " has no POSITION attribute");
  check_index(pos_it->second, m_.accessors, who + " POSITION", "accessor");
  const tinygltf::Accessor* pa = &m_.accessors[pos_it->second];
  if (pa->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa->type != TINYGLTF_TYPE_VEC3 || pa->normalized)
    fail("accessor " + std::to_string(pos_it->second) + " (" + who + " POSITION) must be float VEC3");
  const AccessorView pv = view(pos_it->second, who + " POSITION");
  const std::size_t nv = pv.count;
  const std::size_t base = mesh.vertices.size();
  if (nv > 0xffffffffull - base) fail(who + ": more than 2^32 vertices in one part");

  std::vector<std::uint32_t> idx;
  std::size_t n = nv;
  if (p.indices >= 0) {
    check_index(p.indices, m_.accessors, who + " indices", "accessor");
    const tinygltf::Accessor& ia = m_.accessors[p.indices];
    if (ia.type != TINYGLTF_TYPE_SCALAR)
      fail("accessor " + std::to_string(p.indices) + " (" + who + " indices) is not SCALAR");
    const AccessorView iv = view(p.indices, who + " indices");
    const int c = iv.component;
    const std::size_t size = c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                             : c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                             : c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                           : 0;
    if (size == 0)
      fail("accessor " + std::to_string(p.indices) + " (" + who + " indices) has componentType " + std::to_string(c) +
           " (need unsigned byte, short or int)");
    idx.resize(iv.count);
    for (std::size_t i = 0; i < iv.count; ++i) {
      const unsigned char* q = iv.data + i * iv.stride;
      std::uint32_t value = 0;
      if (size == 1)
        value = *q;
      else if (size == 2) {
        std::uint16_t s;
        std::memcpy(&s, q, 2);
        value = s;
      } else
        std::memcpy(&value, q, 4);
      if (value >= nv)
        fail(who + " index " + std::to_string(i) + " is " + std::to_string(value) + ", but POSITION has only " +
             std::to_string(nv) + " vertices");
      idx[i] = value;
    }
    n = iv.count;
  }
  auto at = [&](std::size_t i) -> std::uint32_t {
    return static_cast<std::uint32_t>(base + (idx.empty() && p.indices < 0 ? i : idx[i]));
  };
  const std::size_t first_tri = mesh.triangles.size();
  if (p.mode == TINYGLTF_MODE_TRIANGLES) {
    if (n % 3 != 0) fail(who + ": TRIANGLES with " + std::to_string(n) + " vertices (not a multiple of 3)");
    for (std::size_t i = 0; i + 2 < n; i += 3) mesh.triangles.emplace_back(at(i), at(i + 1), at(i + 2));
  } else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < n; ++i)  // glTF 2.0 spec, 3.7.2.1: keep every triangle's winding
      mesh.triangles.emplace_back(at(i), at(i + 1 + i % 2), at(i + 2 - i % 2));
  } else {  // TRIANGLE_FAN
    for (std::size_t i = 1; i + 1 < n; ++i) mesh.triangles.emplace_back(at(i), at(i + 1), at(0));
  }
  if (mesh.triangles.size() == first_tri) {
    ++empty_triangle_prims_;
    return;
  }
  mesh.vertices.reserve(base + nv);
  for (std::size_t i = 0; i < nv; ++i) {
    float f[3];
    std::memcpy(f, pv.data + i * pv.stride, sizeof f);
    if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2]))
      fail(who + " POSITION " + std::to_string(i) + " is not finite (NaN or infinity)");
    mesh.vertices.emplace_back(f[0], f[1], f[2]);
  }
  use_double_positions(p, who, mesh, base);
}

// The lossless copy that ofs writes beside POSITION (see gltf_save.h): primitive extras
// {"ofs_positions_f64": {"bufferView": V}}, V holding #POSITION x 3 little-endian doubles.
// Used only when every double rounds to the float POSITION stored beside it (a file edited by
// another tool keeps its floats); otherwise a note says it was ignored.
void Converter::use_double_positions(const tinygltf::Primitive& p, const std::string& who, Mesh& mesh,
                                     std::size_t base) {
  const bool float32_before = scene_.float32_data;
  scene_.float32_data = true;  // unless the lossless copy below replaces the floats
  if (!p.extras.IsObject() || !p.extras.Has("ofs_positions_f64")) return;
  const tinygltf::Value& x = p.extras.Get("ofs_positions_f64");
  const std::size_t nv = mesh.vertices.size() - base;
  auto ignore = [&](const std::string& why) {
    scene_.notes.push_back(who + ": ofs_positions_f64 ignored (" + why + ")");
  };
  if (!x.IsObject() || !x.Has("bufferView") || !x.Get("bufferView").IsInt()) return ignore("no bufferView");
  const int vi = x.Get("bufferView").GetNumberAsInt();
  if (vi < 0 || static_cast<std::size_t>(vi) >= m_.bufferViews.size()) return ignore("bad bufferView");
  const tinygltf::BufferView& bv = m_.bufferViews[vi];
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m_.buffers.size()) return ignore("bad buffer");
  const std::size_t size = m_.buffers[bv.buffer].data.size();
  if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset || bv.byteLength != nv * 24)
    return ignore("bufferView does not hold 3 doubles per vertex");
  const unsigned char* d = m_.buffers[bv.buffer].data.data() + bv.byteOffset;
  std::vector<glm::dvec3> exact(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    double v[3];
    std::memcpy(v, d + 24 * i, sizeof v);
    const glm::dvec3& f = mesh.vertices[base + i];
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(v[k]) || static_cast<double>(static_cast<float>(v[k])) != f[k])
        return ignore("it does not match POSITION");
    exact[i] = glm::dvec3(v[0], v[1], v[2]);
  }
  std::copy(exact.begin(), exact.end(), mesh.vertices.begin() + static_cast<std::ptrdiff_t>(base));
  scene_.float32_data = float32_before;
}

glm::dmat4 Converter::local(int node) const {
  const tinygltf::Node& n = m_.nodes[node];
  const std::string who = "node " + std::to_string(node);
  auto check = [&](const std::vector<double>& v, std::size_t want, const char* what) {
    if (!v.empty() && v.size() != want)
      fail(who + " " + what + " has " + std::to_string(v.size()) + " numbers (need " + std::to_string(want) + ")");
    for (double d : v)
      if (!std::isfinite(d)) fail(who + " " + what + " is not finite");
  };
  check(n.matrix, 16, "matrix");
  check(n.translation, 3, "translation");
  check(n.rotation, 4, "rotation");
  check(n.scale, 3, "scale");
  return gltf_local_matrix(n.matrix, n.translation, n.rotation, n.scale);
}

void Converter::add_camera(int node, const glm::dmat4& world) {
  const tinygltf::Node& n = m_.nodes[node];
  const tinygltf::Camera& c = m_.cameras[n.camera];
  const std::string label = "camera " + std::to_string(n.camera) + (c.name.empty() ? "" : " '" + c.name + "'");
  if (c.type != "perspective") {
    scene_.notes.push_back(label + " is " + c.type + ", not perspective; ignored");
    return;
  }
  camera_world_.push_back(world);
  camera_node_.push_back(node);
}

void Converter::run() {
  if (m_.scenes.empty()) fail("the file has no scenes (an empty scene)");
  int si = m_.defaultScene >= 0 ? m_.defaultScene : 0;
  check_index(si, m_.scenes, "\"scene\"", "scene");
  const tinygltf::Scene& s = m_.scenes[si];
  std::vector<char> seen(m_.nodes.size(), 0);
  struct Visit {
    int node;
    glm::dmat4 parent;
  };
  std::vector<Visit> stack, mesh_nodes;
  std::vector<int> parent_node(m_.nodes.size(), -1);  // for Part::groups
  for (auto it = s.nodes.rbegin(); it != s.nodes.rend(); ++it) {
    check_index(*it, m_.nodes, "scene " + std::to_string(si), "node");
    stack.push_back({*it, glm::dmat4(1.0)});
  }
  while (!stack.empty()) {
    const Visit visit = stack.back();
    stack.pop_back();
    const int ni = visit.node;
    const glm::dmat4 parent = visit.parent;
    if (seen[ni]) fail("node " + std::to_string(ni) + " is reached twice (a cycle, or two parents)");
    seen[ni] = 1;
    const tinygltf::Node& n = m_.nodes[ni];
    const glm::dmat4 world = parent * local(ni);
    const std::string who = "node " + std::to_string(ni);
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) {
      check_index(*it, m_.nodes, who, "child node");
      if (parent_node[*it] < 0) parent_node[*it] = ni;
      stack.push_back({*it, world});
    }
    if (n.camera >= 0) {
      check_index(n.camera, m_.cameras, who, "camera");
      add_camera(ni, world);
    }
    if (n.mesh < 0) continue;
    check_index(n.mesh, m_.meshes, who, "mesh");
    total_triangles_ += triangles_in(m_.meshes[n.mesh]);
    mesh_nodes.push_back({ni, world});
  }
  // Counted for the whole scene before any mesh is copied.
  if (total_triangles_ > kMaxTriangles)
    fail("more than " + std::to_string(kMaxTriangles) + " triangles in the scene (nodes instancing large meshes?)");
  for (const Visit& mn : mesh_nodes) {
    const int ni = mn.node;
    const glm::dmat4& world = mn.parent;
    const tinygltf::Node& n = m_.nodes[ni];
    const std::string who = "node " + std::to_string(ni);
    const tinygltf::Mesh& mesh = m_.meshes[n.mesh];
    Part part;
    part.name = n.name;
    part.gltf_node = ni;
    // The names of the nodes above, root first: the nearest kMaxGroups of a deeper chain
    // (a 50,000-deep hierarchy is not copied per node).
    constexpr int kMaxGroups = 64;
    for (int a = parent_node[ni]; a >= 0 && int(part.groups.size()) < kMaxGroups; a = parent_node[a])
      part.groups.push_back(m_.nodes[a].name.empty() ? "node " + std::to_string(a) : m_.nodes[a].name);
    std::reverse(part.groups.begin(), part.groups.end());
    part.transform = world;
    bool targets = false;
    for (std::size_t k = 0; k < mesh.primitives.size(); ++k) {
      const tinygltf::Primitive& p = mesh.primitives[k];
      const std::string pwho = "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(k);
      if (p.mode == TINYGLTF_MODE_POINTS) {
        ++skipped_points_;
        continue;
      }
      if (p.mode >= TINYGLTF_MODE_LINE && p.mode <= TINYGLTF_MODE_LINE_STRIP) {
        ++skipped_lines_;
        continue;
      }
      if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          p.mode != TINYGLTF_MODE_TRIANGLE_FAN)
        fail(pwho + " has an invalid mode " + std::to_string(p.mode));
      targets = targets || !p.targets.empty();
      add_primitive(p, pwho, part.mesh);
    }
    const std::string label = who + (n.name.empty() ? "" : " '" + n.name + "'");
    if (part.mesh.triangles.empty()) {
      scene_.notes.push_back(label + ": mesh " + std::to_string(n.mesh) + " has no triangles; skipped");
      continue;
    }
    if (targets) scene_.notes.push_back(label + ": morph targets ignored (base shape used)");
    if (n.skin >= 0) scene_.notes.push_back(label + ": skin ignored (mesh used as stored)");
    read_mates(n, part.name, label);
    scene_.parts.push_back(std::move(part));
  }
  if (skipped_points_ + skipped_lines_ > 0)
    scene_.notes.push_back(std::to_string(skipped_points_) + " POINTS and " + std::to_string(skipped_lines_) +
                           " LINES primitives skipped");
  if (scene_.parts.empty()) {
    if (skipped_points_ + skipped_lines_ > 0)
      fail("no triangles in scene " + std::to_string(si) + ": its meshes hold only points or lines");
    fail("no triangles in scene " + std::to_string(si) + " (an empty scene: " + std::to_string(s.nodes.size()) +
         " root nodes, no triangle meshes)");
  }

  // Cameras: eye at the node's origin, looking down its -Z with its +Y up; the target is put
  // at the scene's centre depth along that direction (or 1 m ahead when the centre is behind).
  Bounds b;
  for (const Part& p : scene_.parts)
    for (const auto& v : p.mesh.vertices) b.add(glm::dvec3(p.transform * glm::dvec4(v, 1.0)));
  for (std::size_t k = 0; k < camera_world_.size(); ++k) {
    const glm::dmat4& w = camera_world_[k];
    const tinygltf::Node& n = m_.nodes[camera_node_[k]];
    const tinygltf::Camera& c = m_.cameras[n.camera];
    const std::string label = "camera " + std::to_string(n.camera) + (c.name.empty() ? "" : " '" + c.name + "'");
    Camera cam;
    cam.name = !c.name.empty() ? c.name : !n.name.empty() ? n.name : "camera_" + std::to_string(n.camera);
    cam.eye = glm::dvec3(w[3]);
    glm::dvec3 fwd = -glm::dvec3(w[2]), up = glm::dvec3(w[1]);
    if (!(glm::length(fwd) > 0.0) || !(glm::length(up) > 0.0)) {
      scene_.notes.push_back(label + ": degenerate node transform; ignored");
      continue;
    }
    fwd = glm::normalize(fwd);
    double d = glm::dot(b.center() - cam.eye, fwd);
    cam.target = cam.eye + fwd * (d > 1e-9 ? d : 1.0);
    cam.up = glm::normalize(up);
    cam.fov_deg = c.perspective.yfov * 180.0 / 3.14159265358979323846;
    if (c.perspective.znear > 0.0) cam.znear = c.perspective.znear;
    if (c.perspective.zfar > cam.znear) cam.zfar = c.perspective.zfar;
    try {
      cam.validate();
    } catch (const Error& e) {
      scene_.notes.push_back(label + ": " + e.what() + "; ignored");
      continue;
    }
    scene_.cameras.push_back(cam);
  }
}

}  // namespace

void gltf_model_to_scene(const std::string& path, const tinygltf::Model& model, Scene& scene) {
  Converter(path, model, scene).run();
}

}  // namespace ofs
