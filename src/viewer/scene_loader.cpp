// Worker-thread scene loading.
#include "src/viewer/scene_loader.h"

#include <exception>
#include <new>

#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "geometry/io/scene_io.h"

namespace ofs::viewer {

namespace {

LoadResult load(std::string path, LoadOptions options) {
  LoadResult r;
  r.path = path;
  try {
    r.scene = load_scene(path, r.document, options);
    if (r.scene->parts.empty()) {
      r.scene.reset();
      r.error = path + ": the scene has no parts";
    } else {
      // The exact structures' memory touched here, off the main thread, not at the first press
      // (geometry/exact/exact.h). An optimization only: a scene the exact core refuses, or too large to
      // build them for, is still loaded, and the press that needs them reports it.
      try {
        prepare_exact_memory(*r.scene);
      } catch (const std::exception&) {
      }
    }
  } catch (const Error& e) {
    r.error = e.what();
  } catch (const std::bad_alloc&) {
    r.error = path + ": out of memory while loading";
  } catch (const std::exception& e) {
    r.error = path + ": " + e.what();
  }
  return r;
}

}  // namespace

bool SceneLoader::start(const std::string& path, const LoadOptions& options) {
  if (busy()) return false;
  path_ = path;
  started_ = std::chrono::steady_clock::now();
  future_ = std::async(std::launch::async, load, path, options);
  return true;
}

std::optional<LoadResult> SceneLoader::poll() {
  if (!busy()) return std::nullopt;
  if (future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
  return future_.get();
}

double SceneLoader::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void SceneLoader::wait() {
  if (busy()) future_.wait();
}

}  // namespace ofs::viewer
