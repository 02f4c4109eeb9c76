// ofs check SCENE [--json] [--tolerance L]: the interference report (geometry/exact/interference.h).
// Exit status: 0 when no pair interferes, 1 when some pair does, 2 on errors.
// JSON schema: {"scene": S, "tolerance": L, "parts": N, "interferences": [{"a", "b", "depth",
// "point": [x,y,z], "face_a", "face_b"}], "contacts": [{"a", "b", "point", "face_a", "face_b"}],
// "mates": [{"kind", "part", "other", "axis", "point", "clearance"}]} (a and b are part names;
// mates: the file's, geometry/mate.h).
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geometry/exact/interference.h"
#include "geometry/io/scene_io.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"

namespace ofs::cli {
namespace {

constexpr const char* kUsage = "check SCENE [--json] [--tolerance LENGTH]";

std::string text(const glm::dvec3& v) {
  std::ostringstream s;
  s << std::setprecision(6) << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

int run_check(const std::vector<std::string>& argv) {
  Args args(argv, {"--tolerance"}, {"--json"});
  args.expect_positional(1, kUsage);
  parse_tolerance_option(args.get("--tolerance"));
  const Scene scene = load_scene(args.positional()[0]);
  const double tol = tolerance_for(scene, args.get("--tolerance"));
  const InterferenceReport rep = check_interference(scene, tol);
  auto name = [&](std::size_t i) { return scene.parts[i].name; };
  if (args.has("--json")) {
    nlohmann::ordered_json j;
    j["scene"] = args.positional()[0];
    j["tolerance"] = tol;
    j["parts"] = scene.parts.size();
    auto pair = [&](const PairReport& r, bool depth) {
      nlohmann::ordered_json p{{"a", name(r.a)}, {"b", name(r.b)}};
      if (depth) p["depth"] = r.depth;
      p["point"] = {r.point.x, r.point.y, r.point.z};
      p["face_a"] = r.face_a;
      p["face_b"] = r.face_b;
      return p;
    };
    j["interferences"] = nlohmann::ordered_json::array();
    for (const PairReport& r : rep.interferences) j["interferences"].push_back(pair(r, true));
    j["contacts"] = nlohmann::ordered_json::array();
    for (const PairReport& r : rep.contacts) j["contacts"].push_back(pair(r, false));
    j["mates"] = nlohmann::ordered_json::array();
    for (const Mate& m : scene.mates)
      j["mates"].push_back({{"kind", to_string(m.kind)},
                            {"part", m.part},
                            {"other", m.other},
                            {"axis", {m.axis.x, m.axis.y, m.axis.z}},
                            {"point", {m.point.x, m.point.y, m.point.z}},
                            {"clearance", m.clearance}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << args.positional()[0] << ": " << scene.parts.size() << " parts, contact tolerance " << tol << " m\n";
    for (const PairReport& r : rep.interferences)
      std::cout << "  interference: '" << name(r.a) << "' and '" << name(r.b) << "', depth " << r.depth << " m at "
                << text(r.point) << " (faces " << r.face_a << ", " << r.face_b << ")\n";
    for (const PairReport& r : rep.contacts)
      std::cout << "  contact: '" << name(r.a) << "' and '" << name(r.b) << "' at " << text(r.point) << "\n";
    for (const Mate& m : scene.mates)
      std::cout << "  mate: '" << m.part << "' " << to_string(m.kind) << " with '" << m.other << "'"
                << (m.kind == MateKind::Pocket ? " at " + text(m.point)
                                               : (m.kind == MateKind::Axial ? ", axis " : ", normal ") + text(m.axis))
                << ", clearance " << m.clearance << " m\n";
    std::cout << rep.interferences.size() << " interfering pairs, " << rep.contacts.size() << " pairs in contact, "
              << scene.mates.size() << " mates\n";
  }
  return rep.interferences.empty() ? 0 : 1;
}

}  // namespace

OFS_COMMAND("check", kUsage, run_check);

}  // namespace ofs::cli
