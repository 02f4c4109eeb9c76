// Headless OpenGL core context through EGL, GL functions through libepoxy.
//
// Display choice, in order (the first that initializes wins):
//   1. a hardware EGL device (EGL_EXT_device_enumeration; a device that does not advertise
//      EGL_MESA_device_software): NVIDIA's EGL, or Mesa with a render node;
//   2. Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): llvmpipe with no display
//      and no /dev/dri;
//   3. any EGL device, software included;
//   4. eglGetDisplay(EGL_DEFAULT_DISPLAY).
// Hardware devices come first because with libglvnd the surfaceless platform is also offered
// on NVIDIA machines (by Mesa's vendor library) and would give llvmpipe instead of the GPU.
// OFS_EGL=surfaceless|device|default forces one of these (for debugging).
// The context is configless (EGL_KHR_no_config_context) and made current with EGL_NO_SURFACE
// (EGL_KHR_surfaceless_context): all rendering goes to FBOs.
#include "render/gl_context.h"

#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include "geometry/error.h"

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif
#ifndef EGL_NO_CONFIG_KHR
#define EGL_NO_CONFIG_KHR ((EGLConfig)0)
#endif

namespace ofs {

struct GlContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string how;  // which display path was used
};

namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
  }
}

// Initializes `d`; returns false (and terminates nothing) if it fails.
bool try_init(EGLDisplay d) {
  if (d == EGL_NO_DISPLAY) return false;
  EGLint major = 0, minor = 0;
  return eglInitialize(d, &major, &minor) == EGL_TRUE;
}

std::vector<EGLDeviceEXT> egl_devices(const char* client_ext) {
  std::vector<EGLDeviceEXT> out;
  if (!has_extension(client_ext, "EGL_EXT_device_enumeration") && !has_extension(client_ext, "EGL_EXT_device_base"))
    return out;
  if (!has_extension(client_ext, "EGL_EXT_platform_device")) return out;
  auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (!query) return out;
  EGLint n = 0;
  if (!query(0, nullptr, &n) || n <= 0) return out;
  out.resize(std::size_t(n));
  if (!query(n, out.data(), &n)) return {};
  out.resize(std::size_t(n));
  return out;
}

bool is_software_device(EGLDeviceEXT dev) {
  auto query = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!query) return false;
  return has_extension(query(dev, EGL_EXTENSIONS), "EGL_MESA_device_software");
}

// Tries to open and initialize a display by the order described at the top of this file.
EGLDisplay open_display(std::string& how, std::string& tried) {
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  const char* force_env = std::getenv("OFS_EGL");
  std::string force = force_env ? force_env : "";
  if (!force.empty() && force != "surfaceless" && force != "device" && force != "default")
    throw Error("OFS_EGL='" + force + "': expected surfaceless, device or default");

  std::vector<EGLDeviceEXT> devices = get_platform_display ? egl_devices(client_ext) : std::vector<EGLDeviceEXT>{};
  auto try_devices = [&](bool hardware_only) -> EGLDisplay {
    for (std::size_t i = 0; i < devices.size(); ++i) {
      bool soft = is_software_device(devices[i]);
      if (hardware_only && soft) continue;
      EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (try_init(d)) {
        how = std::string("EGL device ") + std::to_string(i) + (soft ? " (software)" : "");
        return d;
      }
      tried += (tried.empty() ? "" : "; ") + std::string("device ") + std::to_string(i) + ": " +
               egl_error_name(eglGetError());
    }
    return EGL_NO_DISPLAY;
  };
  auto try_surfaceless = [&]() -> EGLDisplay {
    if (!get_platform_display || !has_extension(client_ext, "EGL_MESA_platform_surfaceless")) return EGL_NO_DISPLAY;
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (try_init(d)) {
      how = "Mesa surfaceless platform";
      return d;
    }
    tried += (tried.empty() ? "" : "; ") + std::string("surfaceless: ") + egl_error_name(eglGetError());
    return EGL_NO_DISPLAY;
  };
  auto try_default = [&]() -> EGLDisplay {
    EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (try_init(d)) {
      how = "EGL default display";
      return d;
    }
    tried += (tried.empty() ? "" : "; ") + std::string("default display: ") + egl_error_name(eglGetError());
    return EGL_NO_DISPLAY;
  };

  EGLDisplay d = EGL_NO_DISPLAY;
  if (force == "surfaceless") return try_surfaceless();
  if (force == "device") return try_devices(false);
  if (force == "default") return try_default();
  if ((d = try_devices(true)) != EGL_NO_DISPLAY) return d;
  if ((d = try_surfaceless()) != EGL_NO_DISPLAY) return d;
  if ((d = try_devices(false)) != EGL_NO_DISPLAY) return d;
  return try_default();
}

EGLContext create_context(EGLDisplay d, int major, int minor) {
  const EGLint attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           major,   EGL_CONTEXT_MINOR_VERSION, minor, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  return eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
}

}  // namespace

void keep_freed_heap_memory() {
#if defined(__GLIBC__)
  static const bool done = [] {
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    return true;
  }();
  (void)done;
#endif
}

int use_spare_raster_threads() {
  static const int set = [] {
    const unsigned cores = std::thread::hardware_concurrency();
    if (cores < 2 || cores > 4 || std::getenv("LP_NUM_THREADS")) return 0;
    setenv("LP_NUM_THREADS", std::to_string(2 * cores).c_str(), 0);
    return int(2 * cores);
  }();
  return set;
}

std::unique_ptr<GlContext> GlContext::create_headless() {
  use_spare_raster_threads();
  keep_freed_heap_memory();
  std::unique_ptr<GlContext> ctx(new GlContext());
  ctx->impl_ = std::make_unique<Impl>();
  Impl& m = *ctx->impl_;
  std::string tried;
  m.display = open_display(m.how, tried);
  if (m.display == EGL_NO_DISPLAY)
    throw Error("headless OpenGL: no EGL display could be initialized (" +
                (tried.empty() ? std::string("no EGL platform available") : tried) + ")");
  const char* ext = eglQueryString(m.display, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_no_config_context") && !has_extension(ext, "EGL_MESA_configless_context")) {
    throw Error("headless OpenGL (" + m.how + "): EGL_KHR_no_config_context is not supported");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    EGLint e = eglGetError();
    throw Error("headless OpenGL (" + m.how + "): eglBindAPI(EGL_OPENGL_API) failed: " + egl_error_name(e));
  }
  m.context = create_context(m.display, 4, 5);
  if (m.context == EGL_NO_CONTEXT) m.context = create_context(m.display, 3, 3);
  if (m.context == EGL_NO_CONTEXT) {
    EGLint e = eglGetError();
    throw Error("headless OpenGL (" + m.how + "): cannot create a 4.5 or 3.3 core context: " + egl_error_name(e));
  }
  ctx->make_current();
  return ctx;
}

GlContext& GlContext::shared_headless() {
  // Never destroyed: renderers may outlive static destruction order, and the driver tears
  // the context down at process exit anyway.
  static GlContext* shared = create_headless().release();
  shared->make_current();
  return *shared;
}

GlContext::~GlContext() {
  if (!impl_) return;
  if (impl_->display != EGL_NO_DISPLAY) {
    if (eglGetCurrentContext() == impl_->context)
      eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    // The display is not terminated: EGL hands every caller the same display handle, and
    // eglTerminate would destroy other GlContexts' contexts on it too.
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  }
}

void GlContext::make_current() {
  if (eglGetCurrentContext() == impl_->context) return;
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    throw Error("headless OpenGL (" + impl_->how +
                "): eglMakeCurrent without a surface failed: " + egl_error_name(eglGetError()));
}

std::string GlContext::renderer_name() const {
  const GLubyte* r = glGetString(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "unknown";
}

std::string GlContext::description() const {
  const GLubyte* v = glGetString(GL_VERSION);
  return renderer_name() + ", OpenGL " + (v ? reinterpret_cast<const char*>(v) : "?") + ", via " + impl_->how;
}

}  // namespace ofs
