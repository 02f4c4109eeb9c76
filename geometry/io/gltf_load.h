// glTF 2.0 loading (tinygltf underneath): the container reader shared with the saver, the
// node-transform maths, and the loader that turns a file into a Scene.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

// A glTF file's two pieces: the JSON text and, for .glb, the BIN chunk's bytes as stored.
struct GltfContainer {
  bool binary = false;             // the file is a GLB container
  std::string json;                // the JSON text (the JSON chunk of a .glb, trailing padding kept)
  std::vector<unsigned char> bin;  // the BIN chunk's bytes (empty when there is none)
  bool has_bin = false;            // a BIN chunk was present (it may be empty)
};

// Reads `path` as a GLB container when it starts with the "glTF" magic, else as JSON text.
// Validates the GLB header and chunk lengths against the file size (truncated or forged
// lengths throw). Does not parse the JSON. Cost: one read of the file.
// Throws ofs::Error("<path>: <problem>"). Safe on untrusted input.
GltfContainer read_gltf_container(const std::string& path);

// A glTF node's local matrix: `matrix` (16 numbers, column-major) when it has 16 entries,
// else T * R * S from `translation` (3), `rotation` (quaternion x, y, z, w; 4) and `scale` (3),
// each empty meaning the default. Precondition: sizes are 0 or as stated (the loader checks).
glm::dmat4 gltf_local_matrix(const std::vector<double>& matrix, const std::vector<double>& translation,
                             const std::vector<double>& rotation, const std::vector<double>& scale);

// Loads a .gltf (external .bin files, data URIs) or .glb file.
// Output: one Part per node with a mesh in the default scene (or scene 0): all its TRIANGLES,
// TRIANGLE_STRIP and TRIANGLE_FAN primitives merged into one mesh (strips and fans converted,
// indexed or not, any index type), transform = the node's world matrix, name = node name,
// gltf_node = node index; one Camera per node with a perspective camera (eye at the node's
// origin, looking down its -Z, up its +Y, fov = yfov). Points and lines are skipped with a
// note; images are never decoded or read (texture files need not exist). Required extensions
// that affect only materials are accepted with a note; geometry-changing or unknown ones throw.
// Positions are the float POSITION values, or the double copy that ofs writes beside them
// (primitive extras "ofs_positions_f64", see gltf_save.h) when it matches them.
// Not done here: names made unique, MeshInfo, finalize (load_scene does them).
// Every index, offset, stride and count is validated before use (accessor within its
// bufferView, view within its buffer, indices < vertex count, finite POSITION of type float
// VEC3, no URI that leaves the file's folder); at most 50 million triangles in all (nodes that
// share a mesh each get a copy, so a small file could otherwise ask for any amount of memory).
// Cost: O(file size + triangles).
// Throws ofs::Error("<path>: <problem>"), one line. Safe on untrusted input.
Scene load_gltf(const std::string& path);

}  // namespace ofs
