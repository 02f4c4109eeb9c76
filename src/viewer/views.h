// Views: the single and four-view layouts (top, front, side, perspective; the paper's
// Figure 7a), each a camera and a rectangle of the window, and the camera moves a 3D editor
// offers (orbit, pan, zoom, frame). Window pixels: top-left origin, y down.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "geometry/camera.h"
#include "geometry/scene.h"
#include "render/renderer.h"

namespace ofs::viewer {

enum class ViewKind { Top, Front, Side, Perspective };
const char* to_string(ViewKind k);

struct View {
  ViewKind kind = ViewKind::Perspective;
  Camera camera;         // eye / target / up / fov; the depth range is fitted per use (view_camera)
  PixelRect rect;        // in window pixels
  unsigned texture = 0;  // the view renderer's texture of its last render (0: none yet; present_views copies it)
  Viewport viewport() const { return {rect.width, rect.height}; }
};

struct Layout {
  bool four = false;
  std::array<View, 4> views;  // indexed by ViewKind
  int single = 3;             // the view shown alone (Perspective)
};

// Cameras for a freshly loaded scene in a `window`-sized area. The perspective view uses the
// same rules as `ofs replay` (--camera, else the scene's first camera, else auto_camera, for a
// full-window viewport); top / front / side look down -Y (up -Z), along -Z and along -X, with a
// 30 degree field of view, fitted to the scene's bounding sphere.
void reset_cameras(Layout& layout, const Scene& scene, const std::optional<Camera>& given, const Viewport& window);
// Places the views in a window of this size: single view = the whole window; four views =
// quadrants (top-left top, top-right perspective, bottom-left front, bottom-right side).
void place_views(Layout& layout, int window_w, int window_h);
// Indices of the views shown now.
std::vector<int> shown_views(const Layout& layout);
// The shown view containing window pixel p, or -1.
int view_at(const Layout& layout, glm::dvec2 p);
// The camera a view renders and drags with: its camera with the depth range fitted to the
// scene at its current pose (cli::fit_depth_range, as `ofs replay` does).
Camera view_camera(const View& view, const Scene& scene);
// A depth range held through a drag: the views' fitted range changes as the dragged part moves
// the scene's bounds, and with it every depth, so a drag frame could not reuse the image of the
// parts that stay (render/view_renderer.h, ViewStyle::static_key). The held range is the first
// fitted one widened (near halved, far by half again); it is used while it holds the fitted
// range; the side the part leaves is widened again (the other stays). Returns `fitted` with the
// held range.
struct DepthRange {
  double znear = 0.0, zfar = 0.0;
};
Camera hold_depth_range(std::optional<DepthRange>& held, Camera fitted);

// Camera moves. dx, dy in pixels. Orbit: turntable about the world Y axis and the camera's
// right axis, around the target (eye and up rotate together, so up never becomes parallel to
// the view direction). Pan: eye and target move in the view plane, the target following the
// cursor. Zoom: the eye moves toward the target by 10% a wheel step (never onto it).
void orbit(Camera& c, double dx, double dy);
void pan(Camera& c, const Viewport& vp, double dx, double dy);
void zoom(Camera& c, double steps);
// Keeps the view direction and moves the camera so that bounds `b` fill the view.
void frame(Camera& c, const Bounds& b, const Viewport& vp);

// "eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG" with every number printed so that parse_camera
// reads back the same doubles (17 significant digits).
std::string camera_text(const Camera& c);

}  // namespace ofs::viewer
