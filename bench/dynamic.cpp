// bench/dynamic: semantic weights where people do harm. Scene families of people who stand still long enough to be
// mapped and then move (a queue of stop-and-go walkers in a corridor, groups in an open hall, a crowded two-floor
// office with sitters at their desks, and as many people on one floor: busy), several seeds each (each seed another
// building of the family and other people), mapped in two modes (the full map; and the camera-led map: odometry with
// loop closure and landmarks), each with the semantic weights off, on, from the ground truth (the oracle: a perfect
// segmentation of the people), and a placebo's (as many features of static points taken out at random: how far chance
// alone moves a map). Per run: ATE, RPE, loops (precision, recall, pose error median and max), the map's landmarks on
// people, their views and what those weigh, and the mean weight of the static points' views. Per family and mode: the
// mean ATE ratios on/off, truth/off and placebo/off, the share of the oracle's gain the weights reach, (1 - on/off) /
// (1 - truth/off), the worst on/off, and the placebo's farthest |placebo/off - 1|; how often each ratio is above the
// per-run bound of weights that never hurt (1.03): of the runs with the weights on, with the oracle's, and of the
// placebo's draws (--placebo-draws N: N placebos per run, each another random set of static points, so that chance's
// rate is measured on the same maps, not guessed); a PNG of the ratios.
//
//   dynamic [--families queue,hall,crowd,busy] [--seeds N] [--first-seed S] [--modes full,camera] [--png PATH] [--tiny]
//           [--weights off,on,truth,placebo]   (some of them; without off, on or truth the runs alone, no summary)
//           [--placebo-draws N]   (placebo runs per family, seed and mode; 1 by default)
//           [--write-scenes DIR]   (each family-seed's scene YAML, FAMILY_SEED.yaml, to run it alone with `strata run`)
//           [--person-ray-tolerance DEG]   (landmarks.person_ray_tolerance_deg: the lidar's ray test, 0 off)
//
// --tiny: the smoke test's case (a small one-floor building with a few stop-and-go walkers, one seed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "arguments.h"
#include "plot.h"
#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/eval/weighting_gain.h"
#include "strata/graph/linear_algebra_threads.h"
#include "strata/sim/simulator.h"

namespace {

using namespace strata;

struct Arguments {
  std::vector<std::string> families{"queue", "hall", "crowd", "busy"};
  std::vector<std::string> modes{"full", "camera"};
  std::vector<std::string> weights{"off", "on", "truth", "placebo"};  // without off, on or truth: no summary
  int seeds = 5;
  int placebo_draws = 1;
  std::uint64_t first_seed = 1;
  std::string png = "dynamic.png";
  std::string scenes_dir;  // when set, each family-seed's scene YAML is written there
  double person_ray_tolerance_deg = LandmarkLayerOptions{}.person_ray_tolerance_deg;
  bool tiny = false;
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  bench::ArgumentReader in(argc, argv, "bench/dynamic.cpp");
  while (in.next()) {
    if (in.is("--families")) a.families = bench::splitList(in.value());
    else if (in.is("--modes")) a.modes = bench::splitList(in.value());
    else if (in.is("--weights")) a.weights = bench::splitList(in.value());
    else if (in.is("--seeds")) a.seeds = in.integer();
    else if (in.is("--placebo-draws")) a.placebo_draws = in.integer();
    else if (in.is("--first-seed")) a.first_seed = std::stoull(in.value());
    else if (in.is("--png")) a.png = in.value();
    else if (in.is("--tiny")) a.tiny = true;
    else if (in.is("--write-scenes")) a.scenes_dir = in.value();
    else if (in.is("--person-ray-tolerance")) a.person_ray_tolerance_deg = in.number();
    else in.unknown();
  }
  if (a.tiny) a.families = {"tiny"}, a.seeds = 1;
  if (a.seeds < 1) throw InvalidArgument("dynamic: --seeds must be at least 1");
  if (a.placebo_draws < 1 || a.placebo_draws > 100) throw InvalidArgument("dynamic: --placebo-draws must be 1 to 100");
  for (const std::string& m : a.modes) {
    if (m != "full" && m != "camera") throw InvalidArgument("dynamic: unknown mode " + m + " (full or camera)");
  }
  return a;
}

// A floor's `generate` line.
std::string floorYaml(const std::string& style, double length, double corridor, double lower, double upper,
                      int per_row) {
  std::ostringstream y;
  y << "  - height: 3.0\n    generate: {style: " << style << ", length: " << length << ", corridor_width: " << corridor
    << ", depth: [" << lower << ", " << upper << "], rooms: [" << per_row << ", " << per_row
    << "], room_width: [3.5, 9], inner_doors: 0.3}\n";
  return y.str();
}

// The `people` line of an office full of people: four slow walkers, stop-and-go walkers, groups of four and sitters,
// the counts drawn as first + index(span) (the speed first, then the stop-and-go count, then the sitters).
std::string officePeopleYaml(Rng& rng, std::pair<int, int> stop_and_go, int groups, std::pair<int, int> sitters) {
  const double speed = rng.uniform(0.4, 0.6);
  const auto walkers = stop_and_go.first + rng.index(static_cast<std::size_t>(stop_and_go.second));
  const auto seated = sitters.first + rng.index(static_cast<std::size_t>(sitters.second));
  std::ostringstream y;
  y << "people: {count: 4, speed: " << speed << ", stop_and_go: " << walkers
    << ", stand_seconds: 30, groups: " << groups << ", group_size: 4, sitters: " << seated << ", sit_seconds: 120}\n";
  return y.str();
}

// Family `family`'s building and people for `seed`, as scene YAML: the sizes and head counts are drawn from the
// seed around the family's shape, so that each seed is another building of its kind.
std::string familyYaml(const std::string& family, std::uint64_t seed) {
  std::uint64_t family_code = 0;
  for (const char c : family) family_code = family_code * 131 + static_cast<unsigned char>(c);
  Rng rng(seed * 104729 + family_code);
  const double length = rng.uniform(24, 32), corridor = rng.uniform(2.2, 2.8);
  const double lower = rng.uniform(4.5, 6.0), upper = rng.uniform(4.5, 6.0);
  int per_row = static_cast<int>(length / 7);
  if (per_row * 9 < length) ++per_row;  // rooms are at most 9 m wide (room_width below)
  std::ostringstream y;
  y << "name: " << family << "\nseed: " << seed << "\nbuilding: {yaw_deg: " << rng.uniform(-40, 40) << "}\nfloors:\n";
  if (family == "tiny") {
    y << floorYaml("corridor", 16, 2.4, 4.5, 4.5, 2) << "trajectory: {revisits: 1}\n"
      << "people: {count: 0, speed: 0.5, stop_and_go: 4, stand_seconds: 30}\n";
  } else if (family == "queue") {
    // People who walk a few metres along the corridor and wait there, over and over.
    y << floorYaml("corridor", length, corridor, lower, upper, per_row) << "trajectory: {revisits: 2}\n"
      << "people: {count: 0, speed: " << rng.uniform(0.5, 0.8) << ", stop_and_go: " << 10 + rng.index(5)
      << ", stand_seconds: " << rng.uniform(30, 50) << "}\n";
  } else if (family == "hall") {
    // Groups standing and talking in an open hall and the largest rooms; a few sitters and walkers.
    y << floorYaml("hall", length, corridor, lower, upper, per_row) << "trajectory: {revisits: 2}\n"
      << "people: {count: 2, speed: 0.8, groups: " << 3 + rng.index(2) << ", group_size: " << 4 + rng.index(2)
      << ", stand_seconds: " << rng.uniform(45, 75) << ", sitters: 3, sit_seconds: 120}\n";
  } else if (family == "crowd") {
    // Two floors of offices with people at their desks, groups, stop-and-go and slow walkers.
    const std::string floor = floorYaml("corridor", length, corridor, lower, upper, per_row);
    y << floor << floor << "trajectory: {revisits: 2}\n" << officePeopleYaml(rng, {6, 4}, 3, {6, 4});
  } else if (family == "busy") {
    // The crowd's people on one corridor floor: as many points of people in the map as the crowd's two floors hold.
    y << floorYaml("corridor", length, corridor, lower, upper, per_row) << "trajectory: {revisits: 2}\n"
      << officePeopleYaml(rng, {7, 3}, 2, {5, 3});
  } else {
    throw InvalidArgument("dynamic: unknown family " + family + " (queue, hall, crowd, busy)");
  }
  return y.str();
}

enum class Weights { Off, On, Truth, Placebo };
const char* weightsName(Weights w) {
  static const char* kNames[] = {"off", "on", "truth", "placebo"};
  return kNames[static_cast<int>(w)];
}

struct Run {
  eval::TruthScores truth;
  double seconds = 0;
};

// `draw`: the placebo's (ignored for the others).
Run mapOnce(const sim::Dataset& d, const std::string& mode, Weights weights, int draw,
            const std::shared_ptr<const Vocabulary>& vocabulary, double person_ray_tolerance_deg) {
  MapperOptions options;
  options.landmarks.person_ray_tolerance_deg = person_ray_tolerance_deg;
  options.layers = mode == "full" ? MapperLayers::Full : MapperLayers::Odometry;
  options.loops.vocabulary = vocabulary;
  options.semantic_weights = weights != Weights::Off;
  const eval::DynamicEvidence evidence = weights == Weights::Truth     ? eval::DynamicEvidence::GroundTruth
                                         : weights == Weights::Placebo ? eval::DynamicEvidence::Placebo
                                                                       : eval::DynamicEvidence::Detector;
  const eval::MapperRun run = eval::runMapper(d, options, {}, {evidence, static_cast<std::uint64_t>(draw)});
  return {*eval::scoreMapperRun(run, d).truth, run.total_seconds};
}

void printRun(const std::string& family, std::uint64_t seed, const std::string& mode, const std::string& weights,
              const Run& r) {
  const eval::LoopScores loops = r.truth.loops.value_or(eval::LoopScores{});
  const eval::LandmarkScores lm = r.truth.landmarks.value_or(eval::LandmarkScores{});
  const double static_views = static_cast<double>(lm.views - lm.views_on_people);
  const double static_weight = static_views > 0 ? (lm.weighted_views - lm.weighted_views_on_people) / static_views : 1;
  std::printf("%-6s %4llu %-6s %-5s %8.5f %8.5f %6.3f %6.3f %5zu %7zu %6zu %7zu %9.1f %7.4f %6.1f %6.1f %6.1f\n",
              family.c_str(), static_cast<unsigned long long>(seed), mode.c_str(), weights.c_str(), r.truth.ate_rmse,
              r.truth.rpe_trans, loops.precision, loops.recall, loops.found, lm.landmarks, lm.on_people,
              lm.views_on_people, lm.weighted_views_on_people, static_weight, 1000 * loops.translation_error_median,
              1000 * loops.translation_error_max, r.seconds);
  std::fflush(stdout);
}

// Weights that never hurt keep on / off at most this on every run (docs/objects.md).
constexpr double kPerRunBound = 1.03;

// Over every family and mode: how many runs are above the per-run bound with the weights on, with the oracle's, and
// how many of the placebo's draws (chance's rate on the same maps).
void printAboveBound(const std::vector<eval::WeightingAtes>& runs) {
  const eval::WeightingGain g = eval::weightingGain(runs, kPerRunBound);
  std::size_t draws = 0;
  for (const eval::WeightingAtes& a : runs) draws += a.placebos.size();
  const auto n = static_cast<double>(runs.size());
  std::printf("runs above %.2fx the weights off: on %.0f of %zu, truth %.0f of %zu", kPerRunBound, g.on_above * n,
              runs.size(), g.truth_above * n, runs.size());
  if (draws > 0) std::printf(", placebo %.0f of %zu draws", g.placebo_above * static_cast<double>(draws), draws);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    setLinearAlgebraThreads(1);  // as the strata tool runs
    const Arguments args = parse(argc, argv);
    std::fprintf(stderr, "dynamic: training the vocabulary on another simulated building\n");
    const auto vocabulary = std::make_shared<const Vocabulary>(eval::simulatedVocabulary());
    std::printf("%-6s %4s %-6s %-5s %8s %8s %6s %6s %5s %7s %6s %7s %9s %7s %6s %6s %6s\n", "family", "seed", "mode",
                "wts", "ATE", "RPE", "loopP", "loopR", "loops", "lmarks", "people", "p.views", "p.weight", "s.mean",
                "lp.med", "lp.max", "s");
    std::map<std::pair<std::string, std::string>, std::vector<eval::WeightingAtes>> ates;  // by family and mode
    double worst_precision = 1;
    for (const std::string& family : args.families) {
      for (int s = 0; s < args.seeds; ++s) {
        const std::uint64_t seed = args.first_seed + static_cast<std::uint64_t>(s);
        const std::string yaml = familyYaml(family, seed);
        if (!args.scenes_dir.empty()) {
          const std::string path = args.scenes_dir + "/" + family + "_" + std::to_string(seed) + ".yaml";
          writeFileAtomically(path, [&](std::ostream& out) { out << yaml; });
        }
        const sim::Dataset d = sim::simulate(sim::parseScene(yaml, family)).dataset;
        for (const std::string& mode : args.modes) {
          eval::WeightingAtes a;
          for (Weights w : {Weights::Off, Weights::On, Weights::Truth, Weights::Placebo}) {
            if (std::find(args.weights.begin(), args.weights.end(), weightsName(w)) == args.weights.end()) continue;
            const int draws = w == Weights::Placebo ? args.placebo_draws : 1;
            for (int draw = 0; draw < draws; ++draw) {
              const Run r = mapOnce(d, mode, w, draw, vocabulary, args.person_ray_tolerance_deg);
              const std::string name = w == Weights::Placebo ? "pl" + std::to_string(draw) : weightsName(w);
              printRun(family, seed, mode, name, r);
              const double ate = r.truth.ate_rmse;
              if (w == Weights::Off) a.off = ate;
              else if (w == Weights::On) a.on = ate;
              else if (w == Weights::Truth) a.truth = ate;
              else a.placebos.push_back(ate);
              if (r.truth.loops && r.truth.loops->found > 0)
                worst_precision = std::min(worst_precision, r.truth.loops->precision);
            }
          }
          if (a.off > 0 && a.on > 0 && a.truth > 0) ates[{family, mode}].push_back(a);
        }
      }
    }
    std::printf("\n%-6s %-6s %5s %9s %9s %9s %7s %9s %9s %8s %7s %7s %7s\n", "family", "mode", "seeds", "ATE off",
                "on/off", "truth/off", "share", "worst on", "plac/off", "plac|d|", "on>b", "tru>b", "plac>b");
    std::vector<bench::StripGroup> groups;
    std::vector<eval::WeightingAtes> all;
    for (const auto& [key, runs] : ates) {
      const eval::WeightingGain g = eval::weightingGain(runs, kPerRunBound);
      double off = 0;
      for (const eval::WeightingAtes& a : runs) off += a.off / static_cast<double>(runs.size());
      std::printf("%-6s %-6s %5zu %9.5f %9.3f %9.3f %7.2f %9.3f %9.3f %8.3f %7.2f %7.2f %7.2f%s\n", key.first.c_str(),
                  key.second.c_str(), g.runs, off, g.on_ratio, g.truth_ratio, g.share, g.worst_on_ratio,
                  g.placebo_ratio, g.placebo_spread, g.on_above, g.truth_above, g.placebo_above,
                  g.truth_ratio <= 0.85 ? "  (oracle gains >= 15%)" : "");
      const std::string name = key.first + " " + key.second;
      bench::StripGroup on{name + " on", {}}, truth{name + " truth", {}}, placebo{name + " placebo", {}};
      for (const eval::WeightingAtes& a : runs) {
        on.values.push_back(a.on / a.off);
        truth.values.push_back(a.truth / a.off);
        for (const double p : a.placebos) placebo.values.push_back(p / a.off);
      }
      for (bench::StripGroup* group : {&on, &truth, &placebo})
        if (!group->values.empty()) groups.push_back(std::move(*group));
      all.insert(all.end(), runs.begin(), runs.end());
    }
    if (!all.empty()) printAboveBound(all);
    std::printf("loop precision, worst run: %.3f\n", worst_precision);
    if (!args.png.empty()) {
      bench::writeStripPlot(
          args.png, "ATE / ATE with the weights off: weights on, the ground truth's, a placebo's (a dot: a seed)",
          groups, 0.4, 1.4);
      std::printf("wrote %s\n", args.png.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynamic: %s\n", e.what());
    return 1;
  }
}
