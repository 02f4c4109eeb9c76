// `ofs replay`: a scripted drag (press, moves, release) through the drag session; prints one
// JSON object per run (see the README) and optionally writes frames and the moved scene.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "render/gl_context.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"
#include "src/core/drag_session.h"

namespace ofs::cli {
namespace {

std::vector<glm::dvec2> parse_path(const std::string& text) {
  std::vector<glm::dvec2> out;
  std::istringstream in(text);
  std::string tok;
  while (in >> tok) {
    glm::dvec2 p;
    char comma = 0;
    std::istringstream t(tok);
    if (!(t >> p.x >> comma >> p.y) || comma != ',' || !(t >> std::ws).eof() || !std::isfinite(p.x) ||
        !std::isfinite(p.y))
      throw Error("--path: '" + tok + "' is not a pixel X,Y");
    out.push_back(p);
  }
  if (out.size() < 2)
    throw Error("--path: needs at least 2 points (the press and one move), got " + std::to_string(out.size()));
  return out;
}

std::vector<glm::dvec2> interpolate(const std::vector<glm::dvec2>& path, int steps) {
  if (steps <= 0) return path;
  std::vector<glm::dvec2> out{path[0]};
  for (std::size_t i = 1; i < path.size(); ++i)
    for (int k = 1; k <= steps + 1; ++k) {
      glm::dvec2 p = path[i - 1] + (path[i] - path[i - 1]) * (double(k) / (steps + 1));
      out.push_back(glm::round(p));
    }
  return out;
}

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// The rotation of a part's transform (its columns' scale removed) as a glTF quaternion x, y, z, w:
// [0, 0, 0, 1] for a part never turned, the turn for one turned (R, E, T, ofs turn).
nlohmann::json rotation_of(const glm::dmat4& m) {
  glm::dmat3 r(m);
  for (int k = 0; k < 3; ++k) {
    const double len = glm::length(r[k]);
    if (len > 0.0) r[k] /= len;
  }
  const glm::dquat q = glm::quat_cast(r);
  const double s = q.w < 0.0 ? -1.0 : 1.0;  // w >= 0: one of the two equal quaternions
  return {s * q.x, s * q.y, s * q.z, s * q.w};
}

nlohmann::json mate_json(const std::optional<Mate>& m) {
  if (!m) return nullptr;
  nlohmann::json j = {{"kind", to_string(m->kind)}, {"part", m->part},        {"other", m->other},
                      {"axis", vec(m->axis)},       {"point", vec(m->point)}, {"clearance", m->clearance}};
  if (m->kind == MateKind::Planar) j["faces"] = {m->part_face, m->other_face};
  return j;
}

// --hide NAME,...: the parts named, as DragOptions::hidden. Unknown names and the dragged part are errors.
std::vector<bool> hidden_parts_option(const Scene& scene, const std::string& list, std::size_t dragged) {
  std::vector<bool> hidden(scene.parts.size(), false);
  std::size_t from = 0;
  while (from <= list.size()) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    const std::string name = list.substr(from, comma - from);
    if (name.empty()) throw Error("--hide: an empty part name in '" + list + "'");
    std::size_t i = 0;
    try {
      i = scene.part_index(name);
    } catch (const Error& e) {
      throw Error(std::string("--hide: ") + e.what());
    }
    if (i == dragged) throw Error("--hide: '" + name + "' is the dragged part");
    hidden[i] = true;
    from = comma + 1;
  }
  return hidden;
}

// --section NX,NY,NZ,OFFSET: the half dot(n, x) > OFFSET cut away (n normalized; not zero).
SectionPlane parse_section_option(const std::string& text) {
  double v[4];
  std::size_t from = 0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t comma = k < 3 ? text.find(',', from) : text.size();
    if (comma == std::string::npos) throw Error("--section: '" + text + "' is not NX,NY,NZ,OFFSET");
    const std::string field = text.substr(from, comma - from);
    char* end = nullptr;
    v[k] = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || !std::isfinite(v[k]))
      throw Error("--section: '" + text + "' is not NX,NY,NZ,OFFSET (four numbers)");
    from = comma + 1;
  }
  const glm::dvec3 n(v[0], v[1], v[2]);
  const double len = glm::length(n);
  if (!(len > 0.0)) throw Error("--section: the normal of '" + text + "' is zero");
  return SectionPlane{n / len, v[3] / len};
}

int run_replay(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--part", "--path", "--technique", "--collision", "--camera", "--size", "--json", "--frames", "--save",
             "--steps", "--tolerance", "--deflection", "--group", "--keep-clearance", "--mates", "--hide", "--section",
             "--step-budget"},
            {});
  const std::string usage =
      "replay SCENE --part NAME --path \"X,Y X,Y ...\" [--technique T] [--collision exact|framebuffer] "
      "[--camera ...] [--size WxH] [--steps N] [--json FILE] [--frames DIR] [--save OUT] [--tolerance L] "
      "[--deflection L] [--group on|off] [--keep-clearance C] [--mates on|off] [--hide NAME,...] "
      "[--section NX,NY,NZ,OFFSET] [--step-budget N|off]";
  args.expect_positional(1, usage);
  if (!args.get("--part")) throw Error("--part NAME is required");
  if (!args.get("--path")) throw Error("--path \"X,Y X,Y ...\" is required");
  DragOptions options;
  options.technique = parse_technique(args.get("--technique").value_or("ofs"));
  options.collision = parse_collision(args.get("--collision").value_or("exact"));
  if (auto g = args.get("--group")) {
    if (*g != "on" && *g != "off") throw Error("--group: '" + *g + "' is not on or off");
    options.group = *g == "on";
    if (options.group && options.collision != CollisionCheck::Exact)
      throw Error("--group on needs --collision exact (the framebuffer check sees one part)");
  }
  if (auto m = args.get("--mates")) {
    if (*m != "on" && *m != "off") throw Error("--mates: '" + *m + "' is not on or off");
    options.mates = *m == "on";
  }
  if (auto c = parse_length_option("--keep-clearance", args.get("--keep-clearance"))) {
    options.keep_clearance = *c;
    if (*c > 0.0 && (options.technique.kind != TechniqueKind::Ofs || options.collision != CollisionCheck::Exact))
      throw Error("--keep-clearance needs --technique ofs and --collision exact");
  }
  if (auto b = args.get("--step-budget")) options.step_work_budget = parse_step_budget_option(*b);
  Viewport vp = parse_size(args.get("--size").value_or("800x600"));
  int steps = 0;
  if (auto s = args.get("--steps")) {
    try {
      std::size_t used = 0;
      steps = std::stoi(*s, &used);
      if (used != s->size() || steps < 0 || steps > 10000) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw Error("--steps: '" + *s + "' is not a whole number 0..10000");
    }
  }
  std::vector<glm::dvec2> path = interpolate(parse_path(*args.get("--path")), steps);
  parse_tolerance_option(args.get("--tolerance"));  // a bad value fails before the load
  const LoadOptions load = load_options_for(args.get("--deflection"));
  Scene scene = load_scene(args.positional()[0], load);
  options.tolerance = tolerance_for(scene, args.get("--tolerance"));
  options.report_engaged = true;
  options.clearance = true;
  const std::size_t part = scene.part_index(*args.get("--part"));
  // What the user could not see (the viewer's hide and section plane): no surface, still collides.
  if (auto h = args.get("--hide")) options.hidden = hidden_parts_option(scene, *h, part);
  if (auto sec = args.get("--section")) options.section = parse_section_option(*sec);
  Camera camera = camera_for(scene, args.get("--camera"), vp);

  GlContext& gl = GlContext::shared_headless();
  (void)gl;
  Renderer renderer(scene);
  DragSession session(scene, renderer, part, camera, vp, path[0], options);
  nlohmann::json out;
  out["scene"] = args.positional()[0];
  out["part"] = scene.parts[part].name;
  out["technique"] = options.technique.name();
  out["collision"] = to_string(options.collision);
  out["viewport"] = {vp.width, vp.height};
  out["camera"] = {
      {"eye", vec(camera.eye)}, {"target", vec(camera.target)}, {"up", vec(camera.up)}, {"fov_deg", camera.fov_deg}};
  out["grab"] = {{"pixel", {path[0].x, path[0].y}}, {"point", vec(session.grab_point_at_press())}};
  out["begin_ms"] = session.begin_ms();
  out["tolerance"] = session.tolerance();
  out["keep_clearance"] = options.keep_clearance;
  out["step_work_budget"] = options.step_work_budget;  // 0: none
  out["hidden"] = nlohmann::json::array();
  for (std::size_t i = 0; i < options.hidden.size(); ++i)
    if (options.hidden[i]) out["hidden"].push_back(scene.parts[i].name);
  out["section"] = options.section
                       ? nlohmann::json{{"normal", vec(options.section->normal)}, {"offset", options.section->offset}}
                       : nlohmann::json(nullptr);
  // Pairs stored interfering (deeper than the tolerance) at the press: each may stay as deep.
  out["stored"] = nlohmann::json::array();
  for (const StoredPair& sp : session.stored_pairs())
    out["stored"].push_back({{"part", scene.parts[sp.part].name}, {"depth", sp.depth}, {"volume", sp.volume}});
  // The ride-along group (--group on): found at the press, each moved by the part's translation.
  out["riders"] = nlohmann::json::array();
  for (std::size_t r : session.riders()) out["riders"].push_back(scene.parts[r].name);
  auto frames = args.get("--frames");
  if (frames) std::filesystem::create_directories(*frames);
  nlohmann::json steps_json = nlohmann::json::array();
  bool last_penetrating = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    DragStep st = session.update(path[i]);
    nlohmann::json s;
    s["pixel"] = {st.pixel.x, st.pixel.y};
    s["translation"] = vec(st.translation);
    s["mode"] = to_string(st.mode);
    if (st.surface_face) {
      FaceRef f = scene.face(*st.surface_face);
      s["surface"] = {{"part", scene.parts[f.part].name}, {"face", *st.surface_face}};
    } else {
      s["surface"] = nullptr;
    }
    s["contact"] = st.relation == Relation::Contact;
    s["penetrating"] = st.relation == Relation::Penetrating;
    s["cut"] = st.cut;  // the work budget stopped its guidance short (the next step goes on)
    last_penetrating = st.relation == Relation::Penetrating;
    if (!session.riders().empty()) {
      s["riders"] = nlohmann::json::object();  // each rider's translation since the press (the part's)
      for (std::size_t r : session.riders())
        s["riders"][scene.parts[r].name] = vec(session.rider_translation(r) - scene.parts[r].translation);
    }
    // The clearance (src/core/clearance.h): the gap to the nearest other part, 0 in contact, a
    // stored fit's depth negated; that part, the two closest points and their features.
    if (st.clearance) {
      const Clearance& c = *st.clearance;
      s["clearance"] = c.distance;
      s["clearance_part"] = scene.parts[c.part].name;
      s["clearance_points"] = {vec(c.on_moved), vec(c.on_other)};
      s["clearance_features"] = {to_string(c.moved_feature), to_string(c.other_feature)};
    } else {
      s["clearance"] = nullptr;
      s["clearance_part"] = nullptr;
    }
    s["engaged"] = nlohmann::json::array();  // stored pairs still interfering here
    for (std::size_t e : st.engaged) s["engaged"].push_back(scene.parts[e].name);
    s["ms"] = st.timings.total_ms;
    s["timings"] = {{"back_render_ms", st.timings.back_render_ms},
                    {"surface_ms", st.timings.surface_ms},
                    {"move_ms", st.timings.move_ms},
                    {"check_ms", st.timings.check_ms},
                    {"clearance_ms", st.timings.clearance_ms}};
    s["queries"] = {{"classify", st.queries.classify},
                    {"toi", st.queries.toi},
                    {"pairs", st.queries.pairs},
                    {"slow_pairs", st.queries.slow_pairs},
                    {"nodes", st.queries.nodes}};
    steps_json.push_back(s);
    if (frames) {
      Scene shown = scene;
      session.commit(shown);
      ColorOptions co;
      co.highlight_face = st.surface_face;
      char name[64];
      std::snprintf(name, sizeof name, "/step-%04zu.png", i);
      write_png(*frames + name, renderer.color(shown, camera, vp, co));
    }
  }
  out["steps"] = steps_json;
  // The release comes after the part has caught up: a last step the work budget cut goes on at
  // the last pixel, as the viewer does while the mouse rests (at most 200 steps).
  const std::vector<DragStep> caught_up = session.catch_up();
  if (!caught_up.empty()) last_penetrating = caught_up.back().relation == Relation::Penetrating;
  out["catch_up_steps"] = caught_up.size();
  out["final"] = {{"translation", vec(session.delta())},
                  {"rotation", rotation_of(scene.parts[part].transform)},
                  {"penetrating", last_penetrating},
                  {"mate", mate_json(session.mate())},
                  {"mate_at_press", mate_json(session.mate_at_press())},
                  {"mate_released", session.mate_released()}};
  if (auto save = args.get("--save")) {
    session.commit(scene);
    save_scene(scene, *save);
  }
  write_json_result(args.get("--json"), out);
  return 0;
}

}  // namespace

OFS_COMMAND("replay",
            "replay SCENE --part NAME --path \"X,Y X,Y ...\" [--technique ofs|visible|mouse-ray|view-plane|axis:XZ] "
            "[--collision exact|framebuffer] [--camera ...] [--size WxH] [--steps N] [--json FILE] [--frames DIR] "
            "[--save OUT] [--tolerance LENGTH] [--deflection LENGTH] [--group on|off] [--keep-clearance LENGTH] "
            "[--mates on|off] [--hide NAME,...] [--section NX,NY,NZ,OFFSET] [--step-budget N|off]",
            run_replay);

}  // namespace ofs::cli
