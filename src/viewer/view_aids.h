// The viewer's CAD view aids (issue 17): hide, show and isolate parts; the section plane; X-ray;
// feature edges; the measure tool; and the style the views are drawn with. The state lives in
// App (src/viewer/app.h); these functions change it and say what they did.
#pragma once
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "render/view_renderer.h"
#include "src/viewer/app.h"

namespace ofs::viewer {

bool is_hidden(const App& app, std::size_t part);
// H: hide the selection (and clear it); Shift+H: hide every other part; Alt+H: show all.
void hide_selected(App& app);
void isolate_selected(App& app);
void show_all(App& app);
void set_hidden(App& app, std::size_t part, bool hidden);

// C: off -> X -> Y -> Z -> view -> off; a new plane goes through the centre of the scene's
// bounds. The wheel with C held moves it along its normal (move_section, by notches of 1% of
// the scene's size).
void cycle_section(App& app);
void set_section(App& app, SectionAxis axis);
void move_section(App& app, double notches);
std::optional<SectionPlane> section_plane(const App& app);

void toggle_xray(App& app);   // X
void toggle_edges(App& app);  // L

// D: the measure tool on or off. A click while it is on picks a point (snapped to the nearest
// vertex within 8 px, else edge within 6 px, else the face), the third starts again; Ctrl+click
// picks a second part, and the exact minimum distance between it and the selection is shown.
void toggle_measure(App& app);
void measure_click(App& app, glm::dvec2 window_pixel, bool ctrl);
double measured_distance(const MeasureAid& m);  // between the two points (0 with fewer)

// How the views are drawn now: tints and the highlighted face (the drag's part and riders, or
// the selection; the pair picked in the interference panel), hidden parts, section, X-ray,
// edges, the selection's outline, and a drag's moving parts with its cache key.
ViewStyle view_style(const App& app);

// The part tree's state column: "interfering" / "contact" from the last interference check,
// "moved" when its pose differs from the one opened, else "".
std::string part_state(const App& app, std::size_t part);

}  // namespace ofs::viewer
