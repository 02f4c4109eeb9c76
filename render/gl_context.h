// GlContext: a current OpenGL core context for offscreen work. Headless through EGL (Mesa's
// surfaceless platform, no display and no /dev/dri needed; the same code uses an NVIDIA EGL
// device), with GL functions loaded by libepoxy. Windows (the viewer) use GLFW's context instead.
#pragma once
#include <memory>
#include <string>

namespace ofs {

class GlContext {
 public:
  // Creates and makes current a headless GL 4.5 core context (falls back to 3.3 core).
  // Throws ofs::Error with the EGL error if none can be made.
  static std::unique_ptr<GlContext> create_headless();
  ~GlContext();
  void make_current();
  std::string renderer_name() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  GlContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofs
