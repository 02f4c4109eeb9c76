// Saving a scene as glTF 2.0 (.gltf or .glb): edits the original document in place when the
// scene came from a glTF file, else writes a fresh one; always through an atomic rename.
#pragma once
#include <string>

#include "geometry/scene.h"

namespace ofs {

struct GltfContainer;  // geometry/io/gltf_load.h

// Writes `scene` to `out_path` (.gltf: JSON text; .glb: binary container; by extension, any
// letter case).
//
// Scene from a .gltf/.glb file (scene.source): the ORIGINAL document is edited, its JSON kept
// member for member; it is `original` (the bytes as loaded, see SourceDocument in
// geometry/io/scene_io.h) when given, else scene.source re-read (correct only while that file
// still is the document the scene was loaded from). Only nodes whose parts moved or turned
// change. A part only moved (transform still the node's original world matrix, translation
// d != 0): for a TRS node `translation` becomes t + P_lin^-1 * d, for a `matrix` node its
// translation column gets P_lin^-1 * d added (P: the parent's world matrix), so the node's
// world pose is T(d) * transform. A part turned (transform changed, as by the viewer's quarter
// turns), or below a turned node: its node's local transform becomes P'^-1 * T(d) * transform
// (P': the parent's world matrix in the saved file), written as `matrix` for a matrix node,
// else as translation, rotation (unit quaternion) and scale (the original scale kept where it
// matches to 1e-12); a transform that is not T * R * S (a turn under a non-uniformly scaled
// parent would shear) throws. A node below a moved or turned part's node that is itself a part
// gets the opposite correction, so that it stays where its own part says; other nodes below
// a moved node move with it. A .glb's BIN chunk is copied byte for byte. Buffers and images:
//  - output in the same folder as the source: external URIs are kept as they are;
//  - output elsewhere: external files are embedded as base64 data URIs (so the output stands
//    alone; no "../" paths, which the loader refuses);
//  - the GLB BIN buffer (no uri) saved as .gltf becomes a data URI.
// Scene from elsewhere (builtin:NAME, STL, OBJ, OFF, PLY): a fresh document, one node + mesh
// per part (name = part name; node `translation` = part translation when the transform is the
// identity, else `matrix` = T(translation) * transform, in doubles), POSITION as float32 (what
// every glTF reader uses) with uint32 indices, and one camera node per scene camera. Beside
// POSITION each primitive carries a lossless copy: extras {"ofs_positions_f64": {"bufferView":
// V}}, V holding #vertices x 3 little-endian doubles; load_gltf uses it when every double
// rounds to the float beside it (so exact fits such as builtin:bolt-plate survive a round
// trip) and otherwise keeps the floats with a note. The buffer is a data URI (.gltf) or the
// BIN chunk (.glb). Vertices outside float range throw.
//
// Atomic: the bytes go to "<out_path>.tmp-XXXXXX" in the same folder (mkstemp), are fsync'ed
// and renamed over out_path; on any failure the temporary file is removed and an existing
// out_path is left byte-identical. Throws ofs::Error("<path>: <problem>") naming out_path (or
// the source file when re-reading it fails). Cost: O(file size).
void save_gltf(const Scene& scene, const std::string& out_path, const GltfContainer* original = nullptr);

}  // namespace ofs
