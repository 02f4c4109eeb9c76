// App: the viewer's whole state, plain data that the per-frame functions (input, drag, UI,
// drawing) read and change: the open scene and its renderer, the views, the selection, the drag
// in progress, the undo history, the loader and the messages shown.
#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/exact/exact.h"
#include "geometry/exact/interference.h"
#include "geometry/io/scene_io.h"
#include "geometry/scene.h"
#include "render/renderer.h"
#include "render/view_renderer.h"
#include "src/core/drag_session.h"
#include "src/viewer/handles.h"
#include "src/viewer/history.h"
#include "src/viewer/scene_loader.h"
#include "src/viewer/timings.h"
#include "src/viewer/viewer_options.h"
#include "src/viewer/views.h"

struct GLFWwindow;

namespace ofs::viewer {

// The section plane: off, or a plane across one world axis or the view direction at an offset.
enum class SectionAxis { Off, X, Y, Z, View };
const char* to_string(SectionAxis a);
struct SectionAid {
  SectionAxis axis = SectionAxis::Off;
  SectionPlane plane;  // valid unless Off: the half dot(normal, x) > offset is cut away
};

// The measure tool: two picked points (snapped to a vertex, an edge or a face) and their
// distance; with two parts picked (Ctrl+click), their exact minimum distance as well.
struct MeasurePoint {
  glm::dvec3 point{0.0};
  std::size_t part = 0;
  std::string snap;  // "vertex" | "edge" | "face"
};
struct MeasureAid {
  bool on = false;
  std::vector<MeasurePoint> points;  // 0, 1 or 2
  std::optional<std::size_t> other;  // the second part for the part-to-part distance (Ctrl+click)
  std::optional<double> part_distance;
  glm::dvec3 on_a{0.0}, on_b{0.0};  // the closest points of that distance
};

}  // namespace ofs::viewer

namespace ofs::viewer {

// One drag of one part in one view, from press to release.
struct Drag {
  std::size_t part = 0;
  int view = 0;
  Camera camera;  // the view's camera at the press, depth range fitted (as ofs replay)
  Viewport vp;
  PartPose start;                        // restored by Esc
  DragOptions options;                   // the press's options; its technique: the one the drag uses now
  std::unique_ptr<DragSession> session;  // the drag: its technique, its pose, its structures
  glm::dvec3 pose() const { return session->part_translation(); }  // the pose shown now
  std::vector<glm::dvec2> path;                                    // view pixels given to the session, press first
  bool replayable = true;  // false once Depth-Pop, Shift-lift, a technique switch or a handle took part
  std::optional<DragStep> last;
  bool lifting = false;                  // Shift held: on the free-space plane
  std::optional<glm::dvec3> last_valid;  // last non-penetrating pose (lift and handle drags)
  Handle handle = Handle::None;          // a handle drag (the axis technique's arrows and squares)
  std::optional<Relation> relation;      // of the pose shown now
  // The ride-along group (App::group, src/core/ride_along.h), found at the press and fixed for
  // the drag: moved by the same delta as the part, checked with it, one undo step with it.
  std::vector<std::size_t> riders;
  std::vector<glm::dvec3> rider_start;  // their translations at the press
  std::string mode;          // "grab" | "surface" | "free" (Shift-lift too) | "popped" | "depth-pop" | "handle"
  std::uint64_t serial = 0;  // one per press: the key of the views' cached static image
  std::array<std::optional<DepthRange>, 4>
      view_depth;  // each view's depth range held through the drag (hold_depth_range)
};

// Camera moves with the mouse.
struct CameraDrag {
  int view = -1;
  bool pan = false;
  glm::dvec2 last{0.0};
};

enum class Modal { None, SaveAs, Open, QuitAsk };

struct App {
  ViewerOptions options;
  GLFWwindow* window = nullptr;
  int width = 0, height = 0;  // framebuffer size

  // The open document.
  bool has_scene = false;
  Scene scene;
  std::string source;       // what was opened (path or builtin:NAME), for the title
  std::string save_path;    // where Ctrl+S writes ("" until known: builtin, mesh files)
  SourceDocument document;  // the opened glTF's bytes, which every save edits (geometry/io/scene_io.h)
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<ViewRenderer> view_renderer;  // the views' shading, edges, section, X-ray (same meshes)
  History history;
  std::vector<PartPose> opened;  // every part's pose as opened (the part tree's "moved")
  std::size_t triangles = 0;

  Layout layout;
  std::optional<std::size_t> selected;
  Technique technique;       // panel / keys 1-5
  Technique axis_technique;  // the axis or plane used by `axis` drags on the part
  CollisionCheck collision = CollisionCheck::Exact;
  bool group = true;  // key G: parts resting on the dragged part (or held in its fits) ride along
  // Stop at clearance C (the panel's field, --keep-clearance): OFS drags with the exact check keep
  // this distance from every other part (DragOptions::keep_clearance); 0: contact.
  double keep_clearance = 0.0;
  bool turn_pending = false;
  bool mates = true;  // key M: a mated part's drag keeps to its mate (DragOptions::mates)  // key T: the next click
                      // picks the face to turn the selection flush onto
  // The contact tolerance (geometry/tolerance.h): nothing = the scene's default (the panel's
  // "auto"), else the length set by --tolerance or the panel's field.
  std::optional<double> tolerance;
  double auto_tolerance = 0.0;     // default_tolerance of the scene (cached: tolerance_of)
  std::string auto_tolerance_key;  // which scene it was computed for
  // The interference report (geometry/exact/interference.h) of the scene as last checked (the panel's
  // button), and the pair clicked in it (highlighted, its first part selected).
  std::optional<InterferenceReport> interference;
  std::optional<std::size_t> interference_pick;
  // CAD view aids (src/viewer/view_aids.h): per-part visibility (H hides the selection, Shift+H
  // isolates it, Alt+H shows all; hidden parts are neither drawn nor picked nor surfaces, but
  // still collide), the section plane (C), X-ray of the selection (X), feature edges (L), and
  // the measure tool (D).
  std::vector<bool> hidden;
  SectionAid section;
  struct {
    bool held = false;    // C is down
    bool was_on = false;  // the section was on at the press (a tap turns it off)
    bool used = false;    // an axis key or the wheel came while C was down
    SectionAxis last_axis = SectionAxis::X;
  } section_hold;
  bool xray = false;
  bool edges = true;
  MeasureAid measure;
  std::string tree_filter;  // the part tree's search field
  bool show_parts = false;  // key P: the Parts panel (tree and view aids)
  std::optional<Drag> drag;
  std::uint64_t drag_serial = 0;  // presses so far (Drag::serial)
  bool drag_warm = false;         // warm_up_drag done for this renderer (src/viewer/drag.h)
  // Each part's exact structure by itself (the ride-along search's first round,
  // src/core/ride_along.h), with the pose it was made (or tried: an empty or refused part) at:
  // made by warm_up_drag, again at an idle frame for a part that moved (keep_part_structures);
  // none for scenes over kKeptPartTriangles.
  struct PartAlone {
    std::optional<PartPose> at;
    std::unique_ptr<ExactStatic> structure;
  };
  static constexpr std::size_t kKeptPartTriangles = 2000000;
  std::vector<PartAlone> part_alone;
  // The moving structures of the last presses (the part and its riders as one,
  // DragSession::exact_mover, most recent last), with what each was made from (the part's and
  // the riders' transforms and the riders' offsets from the part, src/viewer/drag.cpp
  // mover_key): a press of the same part and riders, none turned nor moved relative to the
  // others, takes one instead of building it (DragOptions::mover). The load's warm-up makes the
  // largest part's. Kept for scenes up to kKeptPartTriangles, and that many triangles in all.
  struct KeptMover {
    std::vector<double> key;
    std::shared_ptr<const ExactMover> mover;
  };
  static constexpr std::size_t kKeptMovers = 4;
  std::vector<KeptMover> kept_movers;
  CameraDrag camera_drag;
  Handle hovered_handle = Handle::None;
  glm::dvec2 cursor{0.0};  // window pixels
  // During a drag: the latest cursor position not stepped yet, and when the first of the
  // events it stands for came (flush_move steps it: one drag step a frame, as events come).
  std::optional<glm::dvec2> pending_move;
  std::chrono::steady_clock::time_point pending_since{};

  SceneLoader loader;
  std::string loading_path;
  std::string open_field;     // the panel's and the Open dialog's text
  std::string save_as_field;  // the Save-as modal's text
  Modal modal = Modal::None;
  bool modal_opened = false;
  bool quit = false;
  bool quit_after_save = false;  // "Save and quit" chose Save as first

  std::string message;
  bool message_error = false;
  std::string last_error;  // stays on the status line's second row until a successful open / save
  double message_time = 0.0;

  // Stats.
  // last_begin_ms: the last press to its drag ready (the pick, the riders and the session).
  double last_step_ms = 0.0, last_begin_ms = 0.0, last_render_ms = 0.0;
  bool dirty_views = true;  // re-render the views' colour images this frame
  bool screenshot = false;  // write one this frame (F12)
  int screenshot_count = 0;
  std::vector<PixelRect> ui_rects;  // the panels' window rectangles last frame (mouse goes to them)
  bool title_dirty = true;
  ViewerTimings timings;  // --timings FILE: recorded while running, written at exit
};

// Messages: shown in the status line; errors also go to stderr, notes to stdout (one line each,
// flushed, so that tests can follow the viewer).
void say(App& app, const std::string& text);
void fail(App& app, const std::string& text);

}  // namespace ofs::viewer
