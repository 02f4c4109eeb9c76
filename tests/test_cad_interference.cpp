// Real CAD data (Debian's occt-misc, read where the package puts it): the screw, nut and rod of
// occ/mal_*.brep and the pump's nut and top cover, imported through OpenCASCADE and merged into
// assemblies; `ofs check`'s report agrees pair by pair with the independent Epeck reference at
// the data's tolerance (the tessellation deflection).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "geometry/exact/interference.h"
#include "geometry/io/scene_io.h"
#include "geometry/scene_merge.h"
#include "geometry/tolerance.h"
#include "tests/reference/reference.h"

using namespace ofs;

namespace {

const std::string kData = "/usr/share/opencascade/data/";

// The files merged as one scene, or nothing when occt-misc is not installed.
std::optional<Scene> assembly(const std::vector<std::string>& files) {
  std::vector<Scene> parts;
  for (const std::string& f : files) {
    if (!std::filesystem::exists(kData + f)) return std::nullopt;
    parts.push_back(load_scene(kData + f));
  }
  return merge_scenes(std::move(parts), files.front());
}

}  // namespace

TEST(CadInterference, ReportAgreesWithTheReferencePairByPair) {
  int checked = 0;
  for (const auto& files :
       std::vector<std::vector<std::string>>{{"occ/mal_vis.brep", "occ/mal_ecrou.brep", "occ/mal_tige.brep"},
                                             {"occ/Pump_Nut.brep", "occ/Pump_TopCover.brep"},
                                             {"step/linkrods.step", "step/screw.step"}}) {
    auto s = assembly(files);
    if (!s) GTEST_SKIP() << "occt-misc is not installed (" << kData << ")";
    const double tol = default_tolerance(*s);
    EXPECT_GT(tol, 0.0);
    const InterferenceReport rep = check_interference(*s, tol);
    std::map<std::pair<std::size_t, std::size_t>, bool> inter, contact;
    for (const PairReport& r : rep.interferences) inter[{r.a, r.b}] = true;
    for (const PairReport& r : rep.contacts) contact[{r.a, r.b}] = true;
    for (std::size_t a = 0; a < s->parts.size(); ++a)
      for (std::size_t b = a + 1; b < s->parts.size(); ++b) {
        const Relation ref = reference_classify(*s, a, s->parts[a].translation, {b}, tol);
        const std::string what = files.front() + ": " + s->parts[a].name + " / " + s->parts[b].name;
        EXPECT_EQ(inter.count({a, b}) > 0, ref == Relation::Penetrating) << what;
        EXPECT_EQ(contact.count({a, b}) > 0, ref == Relation::Contact) << what;
        ++checked;
      }
    std::printf("%s: %zu parts, tolerance %g m, %zu interfering, %zu in contact\n", files.front().c_str(),
                s->parts.size(), tol, rep.interferences.size(), rep.contacts.size());
  }
  EXPECT_GE(checked, 5);
}

TEST(CadInterference, MergedScenesKeepEveryPartAndTheLargestDeflection) {
  auto s = assembly({"occ/mal_vis.brep", "occ/mal_ecrou.brep", "occ/mal_tige.brep"});
  if (!s) GTEST_SKIP() << "occt-misc is not installed";
  EXPECT_EQ(s->parts.size(), 3u);
  double d = 0.0;
  for (const char* f : {"occ/mal_vis.brep", "occ/mal_ecrou.brep", "occ/mal_tige.brep"})
    d = std::max(d, load_scene(kData + f).deflection);
  EXPECT_EQ(s->deflection, d);
  EXPECT_EQ(default_tolerance(*s), d);
  for (const Part& p : s->parts) EXPECT_EQ(p.gltf_node, -1);
}
