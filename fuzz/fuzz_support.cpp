#include "fuzz_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "strata/sim/scene.h"
#include "strata/sim/simulator.h"

namespace strata::fuzz {
namespace {

// Small in every count the readers loop over, so that an input is read in well under a millisecond.
constexpr const char* kTinyScene = R"(name: tiny
seed: 5
floors:
  - height: 2.6
    rooms:
      - {name: A, min: [0, 0], size: [4, 3]}
      - {name: B, min: [4, 0], size: [3, 3]}
    doors:
      - {rooms: [A, B]}
people: {count: 1, stop_and_go: 1, speed: 0.5}
trajectory: {revisits: 0}
sensors:
  lidar: {beams: 2, vertical_fov_deg: 20, horizontal_step_deg: 30}
  camera: {max_features: 8, words: 32}
)";
constexpr std::size_t kKeyframes = 3;

template <class T, class Keep>
void keepIf(std::vector<T>* items, Keep keep) {
  items->erase(std::remove_if(items->begin(), items->end(), [&](const T& x) { return !keep(x); }), items->end());
}

std::vector<std::string>& scratchDirectories() {
  static std::vector<std::string> directories;
  return directories;
}

void removeScratchDirectories() {
  for (const std::string& d : scratchDirectories()) {
    std::error_code ignored;
    std::filesystem::remove_all(d, ignored);
  }
}

}  // namespace

std::string scratchDirectory(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  std::string base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp ? tmp : "/tmp");
  std::string path = base + "/strata-fuzz-" + name + "-XXXXXX";
  if (!::mkdtemp(path.data())) throw std::runtime_error("cannot create a scratch directory in " + base);
  if (scratchDirectories().empty()) std::atexit(removeScratchDirectories);
  scratchDirectories().push_back(path);
  return path;
}

void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !written) throw std::runtime_error("cannot write " + path);
}

sim::Dataset tinyDataset() {
  sim::Dataset d = sim::simulate(sim::parseScene(kTinyScene, "tiny (fuzz)")).dataset;
  const std::size_t n = std::min(kKeyframes, d.odometry.size());
  d.odometry.resize(n);
  d.timestamps.resize(n);
  d.scans.resize(n);
  keepIf(&d.features, [&](const sim::FeatureObservation& f) { return f.keyframe < n; });
  keepIf(&d.detections, [&](const sim::Detection& x) { return x.keyframe < n; });
  if (d.truth) {
    sim::GroundTruth& g = *d.truth;
    g.poses.resize(n);
    g.keyframe_floor.resize(n);
    g.keyframe_room.resize(n);
    g.revisits.clear();
    if (g.landmarks.size() > 16) g.landmarks.resize(16);
  }
  return d;
}

}  // namespace strata::fuzz
