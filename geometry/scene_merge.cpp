// merge_scenes (geometry/scene_merge.h).
#include "geometry/scene_merge.h"

#include <algorithm>

namespace ofs {

Scene merge_scenes(std::vector<Scene> scenes, const std::string& source) {
  Scene out;
  out.source = source;
  for (Scene& s : scenes) {
    for (Part& p : s.parts) {
      p.gltf_node = -1;  // no single source document
      out.parts.push_back(std::move(p));
    }
    if (out.cameras.empty()) out.cameras = s.cameras;
    out.notes.insert(out.notes.end(), s.notes.begin(), s.notes.end());
    out.float32_data = out.float32_data || s.float32_data;
    out.deflection = std::max(out.deflection, s.deflection);
  }
  out.make_names_unique();
  out.finalize();
  return out;
}

}  // namespace ofs
