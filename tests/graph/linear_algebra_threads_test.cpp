#include "strata/graph/linear_algebra_threads.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <thread>

#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/synthetic_pose_graph.h"

extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags);

namespace strata {
namespace {

// What the OpenMP region below saw: how many times its body ran, on which threads, and the deepest nesting of
// regions (libgomp counts even a one-thread team as a level; a region run without a team is level 0).
struct RegionRecord {
  std::atomic<int> runs{0}, level{0};
  std::mutex mutex;
  std::set<std::thread::id> threads;
};

int openMpLevel() {
  using Level = int (*)();
  static const auto level = reinterpret_cast<Level>(dlsym(RTLD_DEFAULT, "omp_get_level"));
  return level ? level() : -1;
}

void recordRegion(void* data) {
  auto* record = static_cast<RegionRecord*>(data);
  ++record->runs;
  record->level = std::max(record->level.load(), openMpLevel());
  const std::lock_guard<std::mutex> lock(record->mutex);
  record->threads.insert(std::this_thread::get_id());
}

// An OpenMP region asking for two threads, entered as compiled OpenMP code enters it (CHOLMOD's, for one).
int threadsOfRegion(std::set<std::thread::id>* threads, int* level) {
  RegionRecord record;
  GOMP_parallel(&recordRegion, &record, 2, 0);
  *threads = record.threads;
  *level = record.level;
  return record.runs;
}

// With one thread set, the region runs once on the calling thread, without libgomp's team; with two, libgomp runs it
// on two threads as before.
TEST(LinearAlgebraThreads, OneThreadRunsParallelRegionsOnTheCallerAndTwoStillGoToOpenMp) {
  std::set<std::thread::id> threads;
  int level = -1;
  ASSERT_TRUE(setLinearAlgebraThreads(1));
  EXPECT_EQ(threadsOfRegion(&threads, &level), 1);
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
  EXPECT_EQ(level, 0);  // no team was made
  ASSERT_TRUE(setLinearAlgebraThreads(2));
  EXPECT_EQ(threadsOfRegion(&threads, &level), 2);
  EXPECT_EQ(level, 1);
  EXPECT_EQ(threads.size(), 2U);
  EXPECT_TRUE(threads.count(std::this_thread::get_id()));
  setLinearAlgebraThreads(1);
}

// The test binary links CHOLMOD (through Ceres and strata_graph), which brings a BLAS and an OpenMP runtime.
TEST(LinearAlgebraThreads, TheLoadedLibrariesTakeTheSettingAndSolvesStillWork) {
  EXPECT_TRUE(setLinearAlgebraThreads(2));
  EXPECT_TRUE(setLinearAlgebraThreads(0));  // clamped to one thread
  EXPECT_TRUE(setLinearAlgebraThreads(1));
  SphereOptions sphere;
  sphere.rings = 6;
  sphere.poses_per_ring = 8;
  const auto r = optimizePoseGraph(makeSpherePoseGraph(sphere).graph, PoseGraphOptions{});
  EXPECT_TRUE(r.summary.converged);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
}

}  // namespace
}  // namespace strata
