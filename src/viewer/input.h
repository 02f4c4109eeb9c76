// Mouse and keyboard: GLFW callbacks that turn events into the viewer's commands and drags
// (installed before ImGui's, which chain to them). Events over a panel go to ImGui only.
#pragma once

#include "src/viewer/app.h"

namespace ofs::viewer {

// Installs the callbacks on app.window (glfwSetWindowUserPointer = &app).
void install_input(App& app);

}  // namespace ofs::viewer
