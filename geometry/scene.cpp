// Scene model: face-id table, unique names, bounds.
#include "geometry/scene.h"

#include <algorithm>
#include <set>

#include "geometry/error.h"

namespace ofs {

glm::dvec3 Part::rest_vertex(std::size_t i) const { return glm::dvec3(transform * glm::dvec4(mesh.vertices[i], 1.0)); }

glm::dvec3 Part::world_vertex(std::size_t i) const { return rest_vertex(i) + translation; }

std::vector<glm::dvec3> Part::world_vertices_at_rest() const {
  std::vector<glm::dvec3> out(mesh.vertices.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = rest_vertex(i);
  return out;
}

void Bounds::add(const glm::dvec3& p) {
  if (empty) {
    min = max = p;
    empty = false;
  } else {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
}

void Bounds::add(const Bounds& b) {
  if (b.empty) return;
  add(b.min);
  add(b.max);
}

void Scene::finalize() {
  face_part_.clear();
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Part& p = parts[i];
    p.first_face = next;
    next += static_cast<std::uint32_t>(p.mesh.triangles.size());
    face_part_.insert(face_part_.end(), p.mesh.triangles.size(), static_cast<std::uint32_t>(i));
  }
}

FaceRef Scene::face(std::uint32_t face_id) const {
  if (face_id >= face_part_.size())
    throw Error("face id " + std::to_string(face_id) + " is out of range (scene has " +
                std::to_string(face_part_.size()) + " faces)");
  std::uint32_t part = face_part_[face_id];
  return FaceRef{part, face_id - parts[part].first_face};
}

std::optional<std::size_t> Scene::find_part(const std::string& name) const {
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts[i].name == name) return i;
  return std::nullopt;
}

std::size_t Scene::part_index(const std::string& name) const {
  if (auto i = find_part(name)) return *i;
  std::string list;
  for (std::size_t i = 0; i < parts.size() && i < 20; ++i) list += (i ? ", " : "") + parts[i].name;
  if (parts.size() > 20) list += ", ...";
  throw Error("unknown part '" + name + "' in " + source + " (parts: " + list + ")");
}

void Scene::make_names_unique() {
  std::set<std::string> used;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Part& p = parts[i];
    std::string base = p.name;
    if (base.empty()) {
      base = p.gltf_node >= 0 ? "node_" + std::to_string(p.gltf_node) : "part_" + std::to_string(i);
      notes.push_back("unnamed part renamed '" + base + "'");
    }
    std::string name = base;
    for (int k = 2; used.count(name); ++k) name = base + "#" + std::to_string(k);
    if (name != p.name && !p.name.empty())
      notes.push_back("duplicate part name '" + p.name + "' renamed '" + name + "'");
    used.insert(name);
    p.name = name;
  }
}

Bounds Scene::part_bounds(std::size_t i) const {
  Bounds b;
  const Part& p = parts[i];
  for (std::size_t v = 0; v < p.mesh.vertices.size(); ++v) b.add(p.world_vertex(v));
  return b;
}

Bounds Scene::bounds() const {
  Bounds b;
  for (std::size_t i = 0; i < parts.size(); ++i) b.add(part_bounds(i));
  return b;
}

double Scene::size() const { return std::max(2.0 * bounds().radius(), 1e-6); }

std::vector<std::size_t> Scene::other_parts(std::size_t part, const std::vector<std::size_t>& except) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (i != part && std::find(except.begin(), except.end(), i) == except.end()) out.push_back(i);
  return out;
}

}  // namespace ofs
