// bench/mapper: the mapper on synthetic scenes with each set of layers, and with loop closure, side by side: ATE,
// RPE, wall-plane F1, floors, loop precision and recall with the share of loops within 5 cm and 1 degree, and
// per-keyframe time (median and p99). The loop vocabulary is trained once on another building (simulatedVocabulary).
//
// --timeline instead runs the default mapper (every layer, loops, objects, landmarks) once per scene and shows how
// its cost grows with the map: the per-keyframe time against the keyframe index (PNG, with a running median), the
// medians over the first 500 keyframes after the first 100 and over the last 500 and their ratio, the p99, the loop
// verification backlog, the global optimization's time, the mapping's total and the peak memory, and the loop
// latency: over the true revisits (episodes of consecutive keyframes that revisit a place), how many a loop closed
// and the keyframes from each one's start until its first loop was in the map (median, 90th percentile, max), with
// the accuracy figures of the run. bench/scenes/tower_long.yaml is the building-scale case (over 8,000 keyframes).
//
//   mapper [--scene small|office|tower|dynamic|SCENE.yaml ...] [--timeline] [--png PREFIX]   (default: office)
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plot.h"
#include "strata/core/errors.h"
#include "strata/graph/linear_algebra_threads.h"
#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/mapping/loop_closer.h"
#include "strata/sim/simulator.h"

namespace {

using namespace strata;

struct Arguments {
  std::vector<std::string> scenes;
  bool timeline = false;
  std::string png = "mapper";
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene" && i + 1 < argc) a.scenes.push_back(argv[++i]);
    else if (arg == "--timeline") a.timeline = true;
    else if (arg == "--png" && i + 1 < argc) a.png = argv[++i];
    else throw InvalidArgument("unknown argument " + arg + " (usage: mapper [--scene NAME ...] [--timeline] [--png P])");
  }
  if (a.scenes.empty()) a.scenes.push_back("office");
  return a;
}

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The median of ms[first, last).
double medianOver(const std::vector<double>& ms, std::size_t first, std::size_t last) {
  first = std::min(first, ms.size());
  last = std::clamp(last, first, ms.size());
  return medianOf(std::vector<double>(ms.begin() + static_cast<long>(first), ms.begin() + static_cast<long>(last)));
}

// Loop latency: the true revisits (query keyframes with a true revisit) in episodes of consecutive keyframes; an
// episode's latency is the keyframes from its first keyframe to the one at which the first loop of a keyframe of
// the episode entered the map (that loop's keyframe plus the loop closer's delay). Episodes no loop closed are
// counted apart.
struct LoopLatency {
  std::size_t episodes = 0, closed = 0;
  double median = 0, p90 = 0, max = 0;  // [keyframes], over the closed episodes
};

LoopLatency loopLatency(const eval::MapperRun& run, const sim::Dataset& d, int delay) {
  std::vector<int> revisiting;
  for (const auto& [match, query] : d.truth->revisits) revisiting.push_back(query);
  std::sort(revisiting.begin(), revisiting.end());
  revisiting.erase(std::unique(revisiting.begin(), revisiting.end()), revisiting.end());
  std::vector<int> looped;  // query keyframes of the loops in the map
  for (const MapLoop& l : run.loops) {
    if (!l.rejected) looped.push_back(l.query);
  }
  std::sort(looped.begin(), looped.end());
  LoopLatency out;
  std::vector<double> latencies;
  for (std::size_t i = 0; i < revisiting.size();) {
    std::size_t j = i + 1;
    while (j < revisiting.size() && revisiting[j] == revisiting[j - 1] + 1) ++j;
    ++out.episodes;
    const auto first = std::lower_bound(looped.begin(), looped.end(), revisiting[i]);
    if (first != looped.end() && *first <= revisiting[j - 1]) latencies.push_back(*first - revisiting[i] + delay);
    i = j;
  }
  out.closed = latencies.size();
  out.median = eval::percentile(latencies, 0.5);
  out.p90 = eval::percentile(latencies, 0.9);
  out.max = latencies.empty() ? 0 : *std::max_element(latencies.begin(), latencies.end());
  return out;
}

void timeline(const std::string& name, const std::shared_ptr<const Vocabulary>& vocabulary, const std::string& png) {
  const sim::SceneDescription scene = sim::sceneByNameOrPath(name);
  const sim::Dataset d = sim::simulate(scene).dataset;
  MapperOptions options;
  options.loops.vocabulary = vocabulary;
  const eval::MapperRun run = eval::runMapper(d, options);
  const eval::MapperScores s = eval::scoreMapperRun(run, d);
  const std::vector<double>& ms = run.keyframe_ms;
  const std::size_t n = ms.size();
  // The first 500 after the first 100 (the map still empty), and the last 500; shorter runs split what they have.
  const std::size_t skip = std::min<std::size_t>(100, n / 10), window = std::min<std::size_t>(500, (n - skip) / 2);
  const double first = medianOver(ms, skip, skip + window), last = medianOver(ms, n - window, n);
  const LoopLatency latency = loopLatency(run, d, options.loops.closer.delay);
  std::printf("%-10s %9zu %10.1f %9.1f %11.1f %11.1f %7.2f %8zu %8.2f %9.2f %9.1f %8.0f %5zu/%-5zu %6.0f %6.0f %6.0f\n",
              scene.name.c_str(), n, s.keyframe_ms_median, s.keyframe_ms_p99, first, last, first > 0 ? last / first : 0.0,
              s.loop_backlog_max, s.loop_backlog_mean, s.global_seconds, s.total_seconds, s.peak_rss_mb,
              latency.closed, latency.episodes, latency.median, latency.p90, latency.max);
  // Where the growth is: the part of each keyframe spent on loop closure and landmarks, and the rest.
  const std::vector<double>& loop = run.loop_ms;
  std::vector<double> rest(n);
  for (std::size_t k = 0; k < n; ++k) rest[k] = ms[k] - (k < loop.size() ? loop[k] : 0.0);
  std::printf("%-10s first / last 500 medians: loops and landmarks %.1f / %.1f ms, the rest %.1f / %.1f ms\n",
              scene.name.c_str(), medianOver(loop, skip, skip + window), medianOver(loop, n - window, n),
              medianOver(rest, skip, skip + window), medianOver(rest, n - window, n));
  // And in the slowest 1% (the keyframes at or above the p99): which part makes them slow, and how many were
  // revisions (every revision_interval keyframes: plane kinds, merges, rooms).
  double tail_loop = 0, tail_rest = 0;
  std::size_t tail = 0, tail_revisions = 0;
  const auto interval = static_cast<std::size_t>(std::max(options.revision_interval, 0));
  for (std::size_t k = 0; k < n; ++k) {
    if (ms[k] < s.keyframe_ms_p99) continue;
    ++tail;
    tail_loop += k < loop.size() ? loop[k] : 0.0;
    tail_rest += rest[k];
    tail_revisions += interval > 0 && (k + 1) % interval == 0;
  }
  if (tail > 0) {
    std::printf("%-10s slowest 1%% (%zu keyframes, %zu of them revisions): loops and landmarks %.1f ms, the rest %.1f "
                "ms (means)\n",
                scene.name.c_str(), tail, tail_revisions, tail_loop / static_cast<double>(tail),
                tail_rest / static_cast<double>(tail));
  }
  const eval::TruthScores& t = *s.truth;
  std::printf("%-10s ATE %.4f m, walls F1 %.3f, rooms F1 %.3f, floors %zu/%zu, loops P %.3f R %.3f\n",
              scene.name.c_str(), t.ate_rmse, t.walls.f1, t.rooms.f1, s.floors_found, t.floors.truth,
              t.loops ? t.loops->precision : 0.0, t.loops ? t.loops->recall : 0.0);
  bench::Series raw{"per keyframe", {}}, running{"median of 51", {}};
  for (std::size_t k = 0; k < n; ++k) {
    raw.points.emplace_back(static_cast<double>(k), ms[k]);
    running.points.emplace_back(static_cast<double>(k), medianOver(ms, k >= 25 ? k - 25 : 0, k + 26));
  }
  const std::string path = png + "_" + scene.name + "_keyframe_ms.png";
  bench::writeLinePlot(path, "Mapper time per keyframe, " + scene.name + " (" + std::to_string(n) + " keyframes)",
                       "keyframe", "ms", {raw, running}, 0, std::max(100.0, 1.2 * s.keyframe_ms_p99));
  std::printf("wrote %s\n", path.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parseArguments(argc, argv);
    setLinearAlgebraThreads(1);  // as the strata tool runs: idle BLAS threads spin (sched_yield) on 2 cores
    const auto vocabulary = std::make_shared<const Vocabulary>(eval::simulatedVocabulary());
    if (args.timeline) {
      std::printf("%-10s %9s %10s %9s %11s %11s %7s %8s %8s %9s %9s %8s %11s %6s %6s %6s\n", "scene", "keyframes",
                  "median ms", "p99 ms", "first500 ms", "last500 ms", "ratio", "backlog", "bkl mean", "global s",
                  "total s", "peak MB", "revisits", "lat50", "lat90", "latmax");
      for (const std::string& name : args.scenes) timeline(name, vocabulary, args.png);
      return 0;
    }
    std::printf("%-10s %-15s %9s %9s %9s %8s %8s %8s %7s %8s %8s %8s %10s %9s %8s\n", "scene", "layers", "keyframes",
                "ATE [m]", "RPE [m]", "ATE/odo", "wall F1", "room F1", "floors", "loop P", "loop R", "5cm/1deg",
                "median ms", "p99 ms", "total s");
    for (const std::string& name : args.scenes) {
      const sim::SceneDescription scene = sim::sceneByNameOrPath(name);
      const sim::Dataset d = sim::simulate(scene).dataset;
      const std::vector<std::pair<MapperLayers, bool>> runs{{MapperLayers::Odometry, false},
                                                            {MapperLayers::Planes, false},
                                                            {MapperLayers::Full, false},
                                                            {MapperLayers::Odometry, true},
                                                            {MapperLayers::Full, true}};
      for (const auto& [layers, loops] : runs) {
        MapperOptions options;
        options.layers = layers;
        if (loops) options.loops.vocabulary = vocabulary;
        const eval::MapperScores s = eval::scoreMapperRun(eval::runMapper(d, options), d);
        const eval::TruthScores& t = *s.truth;
        const eval::LoopScores l = t.loops.value_or(eval::LoopScores{0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
        const std::string label = std::string(toString(layers)) + (loops ? "+loops" : "");
        std::printf("%-10s %-15s %9zu %9.3f %9.3f %8.2f %8.3f %8.3f %4zu/%-2zu %8.3f %8.3f %8.3f %10.1f %9.1f %8.1f\n",
                    scene.name.c_str(), label.c_str(), s.keyframes, t.ate_rmse, t.rpe_trans,
                    t.ate_rmse / t.ate_rmse_odometry, t.walls.f1, t.rooms.f1, s.floors_found, t.floors.truth,
                    l.precision, l.recall, l.within_5cm_1deg, s.keyframe_ms_median, s.keyframe_ms_p99, s.total_seconds);
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "mapper: %s\n", e.what());
    return 1;
  }
}
