// Saves survive SIGKILL: a child process saves a scene over an existing file and is killed at a
// random moment (from before it starts writing to after it has finished), 120 times (50 + 50 + 20), for .glb
// and .gltf targets and for a scene from a glTF file as well as a built-in one. Afterwards the
// target must be byte for byte either the old file or the complete new one, never a mix or a
// truncation. save_scene writes "<target>.tmp-XXXXXX" and renames it over the target, so a
// kill before the rename can leave that temporary file behind (nothing can remove it after
// SIGKILL); the test counts and removes such leftovers, and checks they never have the
// target's own name.
#include <gtest/gtest.h>

#include "temp_dir.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "geometry/io/scene_io.h"

using namespace ofs;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return ofs::testing::temp_dir("save_kill"); }

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Case {
  std::string name;
  Scene old_scene, new_scene;  // what the target holds before, and what the save writes
  std::string ext;
};

struct Tally {
  int old_file = 0, new_file = 0, leftovers = 0;
};

// One kill: the target holds the old bytes; a child saves new_scene over it and is killed
// after `delay`. Returns false (with a test failure) if the target is neither old nor new.
void kill_one(const Case& c, const fs::path& target, const std::string& old_bytes, const std::string& new_bytes,
              std::chrono::microseconds delay, Tally& tally, int round) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      save_scene(c.new_scene, target.string());
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_FALSE(WIFEXITED(st) && WEXITSTATUS(st) != 0) << "the save itself failed (round " << round << ")";
  const std::string now = read_all(target);
  const bool is_old = now == old_bytes, is_new = now == new_bytes;
  EXPECT_TRUE(is_old || is_new) << c.name << " round " << round << ": after SIGKILL at " << delay.count()
                                << " us the target has " << now.size() << " bytes, neither the old ("
                                << old_bytes.size() << ") nor the new (" << new_bytes.size() << ") file";
  tally.old_file += is_old;
  tally.new_file += is_new;
  for (const auto& e : fs::directory_iterator(target.parent_path())) {
    const std::string n = e.path().filename().string();
    if (n.rfind(target.filename().string() + ".tmp-", 0) == 0) {
      ++tally.leftovers;
      fs::remove(e.path());
    }
  }
  // Back to the old file for the next round.
  if (!is_old) {
    std::ofstream(target, std::ios::binary | std::ios::trunc) << old_bytes;
  }
}

void run_case(const Case& c, int rounds, std::mt19937& rng) {
  const fs::path dir = temp_dir() / c.name;
  fs::create_directories(dir);
  const fs::path target = dir / ("scene" + c.ext);
  const fs::path fresh = dir / ("expected" + c.ext);
  // The expected new bytes: the same save, uninterrupted, to another name in the same folder.
  save_scene(c.old_scene, target.string());
  const std::string old_bytes = read_all(target);
  const auto t0 = std::chrono::steady_clock::now();
  save_scene(c.new_scene, fresh.string());
  const auto save_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
  const std::string new_bytes = read_all(fresh);
  fs::remove(fresh);
  ASSERT_NE(old_bytes, new_bytes);
  ASSERT_GT(old_bytes.size(), 1000u);
  // Delays from 0 to twice an uninterrupted save (plus the fork): kills before, during and after.
  // A loaded machine makes the forked save slower than the one timed here: while no kill has
  // landed after the rename, the range doubles every 10 rounds (up to 8 times as many rounds).
  long hi = 2 * save_us.count() + 2000;
  Tally tally;
  int done = 0;
  for (; done < 8 * rounds && !::testing::Test::HasFailure(); ++done) {
    if (done >= rounds && tally.old_file > 0 && tally.new_file > 0) break;
    if (done > 0 && done % 10 == 0 && tally.new_file == 0) hi *= 2;
    std::uniform_int_distribution<long> d(0, hi);
    kill_one(c, target, old_bytes, new_bytes, std::chrono::microseconds(d(rng)), tally, done);
  }
  std::printf("%s: save %ld us; %d kills left the old file, %d the new one; %d temporary files left behind\n",
              c.name.c_str(), long(save_us.count()), tally.old_file, tally.new_file, tally.leftovers);
  EXPECT_EQ(tally.old_file + tally.new_file, done);
  // The kills landed on both sides of the rename (so the test exercised interrupted saves).
  EXPECT_GT(tally.old_file, 0) << c.name;
  EXPECT_GT(tally.new_file, 0) << c.name;
}

Case moved(const std::string& name, const std::string& source, const std::string& ext) {
  Case c;
  c.name = name;
  c.ext = ext;
  c.old_scene = load_scene(source);
  c.new_scene = c.old_scene;
  c.new_scene.parts[0].translation += glm::dvec3(0.125, 0.25, -0.5);
  return c;
}

TEST(SaveKill, BuiltinSceneAsGlbIsNeverPartial) {
  std::mt19937 rng(7);
  run_case(moved("lounge_glb", "builtin:lounge", ".glb"), 50, rng);
}

TEST(SaveKill, BuiltinSceneAsGltfIsNeverPartial) {
  std::mt19937 rng(8);
  run_case(moved("lounge_gltf", "builtin:lounge", ".gltf"), 50, rng);
}

TEST(SaveKill, GltfSourceSavedElsewhereIsNeverPartial) {
  // A scene from a .gltf with an external buffer, saved into another folder: the buffer is
  // embedded, so the save re-reads the source and writes megabytes.
  std::mt19937 rng(9);
  run_case(moved("sheenchair_glb", std::string(OFS_SHARED_DIR) + "/data/gltf/SheenChair/glTF/SheenChair.gltf", ".glb"),
           20, rng);
}

}  // namespace
