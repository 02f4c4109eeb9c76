// SceneLoader: loads a scene on a worker thread (load_scene), so the window stays responsive
// while a large file is read; the main thread polls it once a frame.
#pragma once
#include <chrono>
#include <future>
#include <optional>
#include <string>

#include "geometry/io/scene_io.h"
#include "geometry/scene.h"

namespace ofs::viewer {

struct LoadResult {
  std::string path;
  std::optional<Scene> scene;  // set on success
  SourceDocument document;     // a glTF file's bytes as loaded (empty for other sources)
  std::string error;           // one line (the ofs::Error text) on failure
};

class SceneLoader {
 public:
  // Starts loading `path` on a worker thread (with `options`: the --deflection of CAD files).
  // Returns false (and starts nothing) while an earlier load is still running.
  bool start(const std::string& path, const LoadOptions& options = LoadOptions{});
  bool busy() const { return future_.valid(); }
  // The result once the worker is done (then the loader is idle again); nothing while busy
  // or idle. Never throws: every failure of load_scene (ofs::Error, bad_alloc, ...) becomes
  // `error`.
  std::optional<LoadResult> poll();
  const std::string& path() const { return path_; }
  double elapsed_s() const;
  // Waits for a running load to finish (at quit); its result is dropped.
  void wait();

 private:
  std::future<LoadResult> future_;
  std::string path_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace ofs::viewer
