// The scene model: a Scene is a list of rigid Parts (triangle meshes in their own frame, a
// world transform, a unique stable name, a global face-id range) plus cameras and load notes.
// The technique only translates parts: a part's pose is `translation` on top of `transform`.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/mate.h"

namespace ofs {

// A triangle mesh in a part's own frame. Vertices in double precision; triangles index
// `vertices` (counter-clockwise seen from outside for closed meshes).
struct Mesh {
  std::vector<glm::dvec3> vertices;
  std::vector<glm::uvec3> triangles;
};

// Topology facts computed once at load (geometry/mesh_topology.h).
struct MeshInfo {
  bool closed = false;    // every edge has exactly two incident triangles (after welding equal positions)
  bool manifold = false;  // edge-manifold and vertex-manifold, consistently oriented
  std::size_t degenerate_triangles = 0;  // zero-area triangles (exactly collinear vertices)
  std::vector<bool> degenerate;          // per triangle; degenerate faces are never chosen as surfaces
  // Shells: the connected components of the welded mesh (triangles sharing an edge), numbered
  // 0, 1, ... in the order of their first triangle. shell is per triangle (kNoShell for a
  // degenerate one); shell_closed per shell: every edge of the shell has exactly two triangles.
  // closed == (every shell is closed) when there is at least one shell.
  static constexpr std::uint32_t kNoShell = 0xffffffffu;
  std::vector<std::uint32_t> shell;
  std::vector<bool> shell_closed;
};

struct Part {
  std::string name;              // unique in the scene (see Scene::make_names_unique)
  Mesh mesh;                     // in the part's own frame
  glm::dmat4 transform{1.0};     // loaded world transform (flattened node hierarchy)
  glm::dvec3 translation{0.0};   // the pose: world-space translation applied after `transform`
  std::uint32_t first_face = 0;  // global face ids [first_face, first_face + triangle count)
  int gltf_node = -1;            // index of the glTF node this part came from, or -1
  // Where the part sits in the file's hierarchy: the names of the nodes above it, root first
  // (glTF parent nodes, the nearest 64 of a deeper chain; the STEP product tree's assemblies);
  // empty for a top-level part.
  std::vector<std::string> groups;
  MeshInfo info;

  std::size_t triangle_count() const { return mesh.triangles.size(); }
  // World position of local vertex i at the current pose: translation + transform * v.
  glm::dvec3 world_vertex(std::size_t i) const;
  // World position of local vertex i at the rest pose: transform * v (translation not applied).
  glm::dvec3 rest_vertex(std::size_t i) const;
  // All vertices in world space at the rest pose (transform applied, translation not).
  std::vector<glm::dvec3> world_vertices_at_rest() const;
};

// Global face id -> (part index, triangle index within that part).
struct FaceRef {
  std::uint32_t part = 0;
  std::uint32_t triangle = 0;
};

struct Bounds {
  glm::dvec3 min{0.0}, max{0.0};
  bool empty = true;
  void add(const glm::dvec3& p);
  void add(const Bounds& b);
  glm::dvec3 center() const { return (min + max) * 0.5; }
  double radius() const { return empty ? 0.0 : glm::length(max - min) * 0.5; }
};

struct Scene {
  std::string source;  // file path or "builtin:NAME"
  std::vector<Part> parts;
  std::vector<Camera> cameras;     // the first is the default view
  std::vector<std::string> notes;  // ignored extensions, degenerate triangles, renamed nodes ...
  std::vector<Mate> mates;         // recorded by drags (geometry/mate.h), saved as node extras
  // How far the stored coordinates can be trusted, for the default contact tolerance
  // (geometry/tolerance.h). Loaders set these; built-in scenes are exact (neither set).
  bool float32_data = false;  // some part's positions were read as float32 (glTF, STL, text files)
  double deflection = 0.0;    // chordal deflection of a tessellated CAD import (m), else 0

  // Assigns face-id ranges in part order and builds the face -> part table. Call after
  // adding or removing parts (loaders and builders do).
  void finalize();
  // O(1): which part and triangle a global face id belongs to. Throws ofs::Error if out of range.
  FaceRef face(std::uint32_t face_id) const;
  std::uint32_t face_count() const { return static_cast<std::uint32_t>(face_part_.size()); }
  // Index of the part with this name, or nothing.
  std::optional<std::size_t> find_part(const std::string& name) const;
  // Index of the part with this name; throws ofs::Error("unknown part 'X' (parts: a, b, ...)").
  std::size_t part_index(const std::string& name) const;
  // Gives every part a unique, non-empty name. An empty name becomes "node_<gltf node index>"
  // (or "part_<index>" for parts not from glTF); the second and later uses of a name N
  // become "N#2", "N#3", ... in part order. Each rename adds a note.
  void make_names_unique();
  // World bounds of part i at its current pose, and of the whole scene.
  Bounds part_bounds(std::size_t i) const;
  Bounds bounds() const;
  // The scene's size: its bounding sphere's diameter (the diagonal of bounds()), at least 1e-6
  // (an empty or one-point scene): the reach of snaps, pops and Depth-Pop, and relative steps.
  double size() const;
  // Every part's index in order but `part`'s and those in `except` (a drag's riders): the
  // static set a part moves against.
  std::vector<std::size_t> other_parts(std::size_t part, const std::vector<std::size_t>& except = {}) const;

 private:
  std::vector<std::uint32_t> face_part_;  // global face id -> part index
};

}  // namespace ofs
