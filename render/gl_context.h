// GlContext: a current OpenGL core context for offscreen work. Headless through EGL (Mesa's
// surfaceless platform, no display and no /dev/dri needed; the same code uses an NVIDIA EGL
// device), with GL functions loaded by libepoxy. Windows (the viewer) use GLFW's context instead.
#pragma once
#include <memory>
#include <string>

namespace ofs {

// Keeps freed heap memory in the process instead of giving it back to the kernel (glibc: the
// trim threshold raised to 256 MiB, the mmap threshold to 32 MiB). Mesa's software rasterizer
// (llvmpipe) allocates each frame's bins from the heap; given back after every frame, they
// were faulted in again by the next, and on a virtual machine the first touch of a 4 KiB page
// costs several microseconds: a full-view frame of a 109k-triangle model spent half its time
// in page faults (82 ms, 36 ms with the memory kept). Process-wide, once; called when a GL
// context is made (GlContext::create_headless, the viewer's window). Elsewhere than glibc it
// does nothing.
void keep_freed_heap_memory();

// On a machine of 2 to 4 cores, gives Mesa's software rasterizer (llvmpipe) twice as many
// raster threads as cores, unless LP_NUM_THREADS is set already: with one per core (its
// default), the drag's small passes (the moving part's back faces, the framebuffer check) ran
// 20-40% slower on the 2-core CI machine (a 4.5k-triangle ball's back image 0.79 -> 0.46 ms, a
// 100k one's 4.2 -> 3.8 ms), and full views the same. The same pixels: the tiles are the same
// work, only shared among more threads. Other drivers ignore the variable. Process-wide, once;
// must run before the GL driver is loaded (GlContext::create_headless calls it; the viewer
// before it opens its window). Returns the thread count it set, 0 where it set none.
int use_spare_raster_threads();

class GlContext {
 public:
  // Creates and makes current a headless GL 4.5 core context (falls back to 3.3 core).
  // Throws ofs::Error with the EGL error if none can be made.
  // Each call opens a new EGL display connection and context (tens of ms on llvmpipe);
  // prefer shared_headless(). Display choice (GPU device first, then Mesa surfaceless, ...)
  // is documented in gl_context.cpp; OFS_EGL=surfaceless|device|default forces one.
  static std::unique_ptr<GlContext> create_headless();
  // The process-wide headless context, created on first use and made current on every call.
  // Use it in the CLI, tests and benchmarks so that everything (renderer, framebuffer
  // collision) shares one context and pays the set-up once. Throws like create_headless().
  static GlContext& shared_headless();
  ~GlContext();
  void make_current();
  std::string renderer_name() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  // One line: GL_RENDERER, GL_VERSION and which EGL path was used. Needs this context current.
  std::string description() const;

 private:
  GlContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofs
