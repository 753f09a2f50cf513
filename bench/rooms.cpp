// bench/rooms: the room layer over a distribution of generated buildings (every floor-plan style, several seeds,
// 1-3 floors), plus the built-in scenes, at sensor noise x1 and x2: per building walls F1, rooms F1, the matched
// rooms' median footprint IoU (and its bound: the true rooms' floors inside their walls, since the ground truth's
// footprints run on the walls' centre lines), ATE and ATE/odometry, objects in the right room (of those whose room was
// found), room use right (of rooms holding two objects or more) and its oracle (the use inferred from the true room
// and its true objects); then per noise level the mean, the 10th percentile and the worst, the shares pooled over
// all objects and rooms, where the room-use misses come from (rooms not found, rooms called corridors, the
// rest: objects missed, misplaced or misclassified), and a PNG of the distributions. Two generated buildings in five have a turned wing.
//
//   rooms [--buildings N] [--first I] [--seed S] [--noise 1,2] [--builtin] [--loops on|off] [--tiny] [--png PATH]
//         [--write-scenes DIR]   (each generated building's scene YAML, to run it alone with `strata run`)
//         [--bound-only]         (only each generated building's IoU bound, from its plan: nothing simulated)
//
// Noise x2: twice the odometry noise, 1 px pixel noise, and a poorer detector (detection probability 0.8, 20%
// confusion, twice the false positives and position noise).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "plot.h"
#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/graph/linear_algebra_threads.h"
#include "strata/core/random.h"
#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/sim/metrics.h"
#include "strata/sim/room_shape.h"
#include "strata/sim/simulator.h"
#include "strata/sim/world.h"

namespace {

using namespace strata;

struct Arguments {
  int buildings = 40;
  int first = 0;  // index of the first generated building (to run a set in parts)
  std::uint64_t seed = 1;
  std::vector<int> noise{1, 2};
  bool builtin = false, loops = true, tiny = false;
  bool bound_only = false;  // print each generated building's IoU bound, map nothing
  std::string png = "rooms.png";
  std::string scenes_dir;  // when set, each generated building's scene YAML is written there
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--buildings" && has_value) a.buildings = std::stoi(argv[++i]);
    else if (arg == "--first" && has_value) a.first = std::stoi(argv[++i]);
    else if (arg == "--seed" && has_value) a.seed = std::stoull(argv[++i]);
    else if (arg == "--noise" && has_value) {
      a.noise.clear();
      std::stringstream list(argv[++i]);
      for (std::string level; std::getline(list, level, ',');) a.noise.push_back(std::stoi(level));
    } else if (arg == "--builtin") a.builtin = true;
    else if (arg == "--loops" && has_value) a.loops = std::string(argv[++i]) != "off";
    else if (arg == "--tiny") a.tiny = true;
    else if (arg == "--bound-only") a.bound_only = true;
    else if (arg == "--png" && has_value) a.png = argv[++i];
    else if (arg == "--write-scenes" && has_value) a.scenes_dir = argv[++i];
    else {
      throw InvalidArgument(
          "unknown argument " + arg +
          " (usage: rooms [--buildings N] [--first I] [--seed S] [--noise 1,2] [--builtin] [--loops on|off] "
          "[--tiny] [--png PATH] [--write-scenes DIR] [--bound-only])");
    }
  }
  if (a.buildings < 0 || a.first < 0 || a.noise.empty())
    throw InvalidArgument("rooms: need --buildings >= 0, --first >= 0 and a noise level");
  return a;
}

// Building `index` of the set as scene YAML: the style cycles, the rest is drawn from the seed.
std::string generatedBuildingYaml(int index, std::uint64_t seed, bool tiny) {
  static const char* kStyles[] = {"corridor", "suites", "enfilade", "hall", "turning", "mixed"};
  Rng rng(seed * 7919 + static_cast<std::uint64_t>(index));
  const std::string style = kStyles[index % 6];
  const int floors = tiny ? 1 : 1 + static_cast<int>(rng.index(3));
  const double length = tiny ? 16 : rng.uniform(22, 34), corridor = rng.uniform(1.8, 2.6);
  const double lower = rng.uniform(4.0, 6.0), upper = rng.uniform(4.5, 6.0);
  const int per_row = std::max(2, static_cast<int>(length / 6));
  std::ostringstream yaml;
  yaml << "name: " << style << index << "\nseed: " << seed * 1000 + static_cast<std::uint64_t>(index)
       << "\nbuilding: {yaw_deg: " << rng.uniform(-45, 45);
  // Two buildings in five have a wing turned by 30-60 degrees (either way).
  if (!tiny && rng.uniform() < 0.4) {
    const double turn = rng.uniform(30, 60) * (rng.uniform() < 0.5 ? -1 : 1);
    yaml << ", wing: {angle_deg: " << turn << ", length: " << rng.uniform(9, 18) << ", depth: " << rng.uniform(4, 6)
         << ", corridor_width: " << rng.uniform(1.8, 2.4) << ", rooms: " << 2 + rng.index(3) << "}";
  }
  yaml << "}\nfloors:\n";
  for (int k = 0; k < floors; ++k) {
    yaml << "  - height: 3.0\n    generate: {style: " << style << ", length: " << length
         << ", corridor_width: " << corridor << ", depth: [" << lower << ", " << upper << "], rooms: [" << per_row
         << ", " << per_row << "], room_width: [3.2, 9], inner_doors: 0.3, closets: 0.3}\n";
  }
  yaml << "trajectory: {revisits: " << (tiny ? 1 : 2) << "}\n";
  return yaml.str();
}

sim::SceneDescription withNoise(sim::SceneDescription s, int level) {
  if (level <= 1) return s;
  sim::OdometrySpec& o = s.sensors.odometry;
  o.translation_noise *= level;
  o.rotation_noise_deg *= level;
  o.min_translation_noise *= level;
  o.min_rotation_noise_deg *= level;
  s.sensors.camera.pixel_noise = 1.0;
  sim::DetectorSpec& d = s.sensors.detector;
  d.detection_probability = 0.8;
  d.confusion_probability = 0.2;
  d.false_positives_per_frame *= 2;
  d.position_noise *= 2;
  return s;
}

struct Row {
  std::string name;
  int noise = 1;
  std::size_t keyframes = 0, floors = 0;
  double walls_f1 = 0, rooms_f1 = 0, iou = 0, iou_bound = 0, ate = 0, ate_ratio = 0, objects_in_room = 1, use = 1;
  double use_oracle = 1;  // room use inferred from the true rooms and their true objects' classes
  std::size_t rooms_true = 0, rooms_found = 0;
  eval::ObjectScores objects;  // the counts, to pool over buildings
};

// The most a map bounded by the walls' faces can reach: the median over true rooms (not stairs) of the IoU of a
// room's floor (its footprint on the walls' centre lines, shrunk by half a wall) with that footprint.
double iouBound(const std::vector<std::vector<Vector2>>& footprints, double wall_thickness) {
  std::vector<double> iou;
  for (const std::vector<Vector2>& footprint : footprints) {
    const double area = sim::polygonArea(footprint);
    if (area > 0) iou.push_back(sim::insetArea(footprint, wall_thickness / 2) / area);
  }
  return iou.empty() ? 0.0 : eval::percentile(iou, 0.5);
}

// The bound from the building's plan, as the simulator builds it (its seed's first draws), without simulating.
double iouBound(const sim::SceneDescription& scene) {
  Rng rng(scene.seed);
  const sim::World world = sim::buildWorld(scene, rng);
  std::vector<std::vector<Vector2>> footprints;
  for (const sim::Room& room : world.rooms) {
    if (room.type != sim::RoomType::Stairs) footprints.push_back(sim::outline(room.parts));
  }
  return iouBound(footprints, scene.building.wall_thickness);
}

Row measure(const sim::SceneDescription& scene, int noise, const MapperOptions& options) {
  const sim::Dataset d = sim::simulate(withNoise(scene, noise)).dataset;
  const eval::MapperScores s = eval::scoreMapperRun(eval::runMapper(d, options), d);
  const eval::TruthScores& t = *s.truth;
  Row r;
  r.name = scene.name;
  r.noise = noise;
  r.keyframes = s.keyframes;
  r.floors = scene.floors.size();
  r.walls_f1 = t.walls.f1;
  r.rooms_f1 = t.rooms.f1;
  r.rooms_true = t.rooms.truth;
  r.rooms_found = t.rooms.found;
  r.iou = t.room_iou_median;
  r.iou_bound = iouBound(scene);
  r.ate = t.ate_rmse;
  r.ate_ratio = t.ate_rmse / t.ate_rmse_odometry;
  if (t.objects && t.objects->in_found_rooms > 0) {
    r.objects_in_room = static_cast<double>(t.objects->in_right_room) / static_cast<double>(t.objects->in_found_rooms);
  }
  if (t.objects && t.objects->use_rooms > 0) {
    r.use = static_cast<double>(t.objects->use_correct) / static_cast<double>(t.objects->use_rooms);
    r.use_oracle = static_cast<double>(t.objects->use_oracle_correct) / static_cast<double>(t.objects->use_rooms);
  }
  if (t.objects) r.objects = *t.objects;
  return r;
}

void printRow(const Row& r) {
  std::printf("%-12s %5d %6zu %9zu %8.3f %8.3f %7zu/%-3zu %8.3f %9.3f %9.4f %8.3f %10.3f %8.3f %8.3f\n", r.name.c_str(),
              r.noise, r.floors, r.keyframes, r.walls_f1, r.rooms_f1, r.rooms_found, r.rooms_true, r.iou, r.iou_bound,
              r.ate, r.ate_ratio, r.objects_in_room, r.use, r.use_oracle);
  std::fflush(stdout);
}

// Mean, 10th percentile and worst of a figure over rows (the worst is the smallest unless `larger_is_worse`).
void printSummary(const std::vector<Row>& rows, int noise) {
  struct Figure {
    const char* name;
    double Row::*value;
    bool larger_is_worse;
  };
  const Figure figures[] = {{"walls F1", &Row::walls_f1, false},
                            {"rooms F1", &Row::rooms_f1, false},
                            {"room IoU median", &Row::iou, false},
                            {"IoU bound (faces)", &Row::iou_bound, false},
                            {"ATE [m]", &Row::ate, true},
                            {"ATE/odometry", &Row::ate_ratio, true},
                            {"objects in right room", &Row::objects_in_room, false},
                            {"room use right", &Row::use, false},
                            {"room use, oracle", &Row::use_oracle, false}};
  std::vector<const Row*> set;
  for (const Row& r : rows) {
    if (r.noise == noise) set.push_back(&r);
  }
  if (set.empty()) return;
  std::printf("noise x%d over %zu buildings:\n", noise, set.size());
  for (const Figure& f : figures) {
    std::vector<double> v;
    for (const Row* r : set) v.push_back(r->*f.value);
    if (f.larger_is_worse) {
      for (double& x : v) x = -x;
    }
    double mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    const double p10 = eval::percentile(v, 0.1), worst = *std::min_element(v.begin(), v.end());
    const double sign = f.larger_is_worse ? -1 : 1;
    std::printf("  %-22s mean %8.4f   10th percentile %8.4f   worst %8.4f\n", f.name, sign * mean, sign * p10,
                sign * worst);
  }
  // The shares over all the set's objects and rooms (each building weighs by its size).
  eval::ObjectScores all;
  for (const Row* r : set) {
    all.in_found_rooms += r->objects.in_found_rooms;
    all.in_right_room += r->objects.in_right_room;
    all.use_rooms += r->objects.use_rooms;
    all.use_correct += r->objects.use_correct;
    all.use_oracle_correct += r->objects.use_oracle_correct;
    all.use_room_missing += r->objects.use_room_missing;
    all.use_called_corridor += r->objects.use_called_corridor;
  }
  auto share = [](std::size_t a, std::size_t b) {
    return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 1.0;
  };
  std::printf("  pooled: objects in right room %.4f (%zu/%zu), room use right %.4f (%zu/%zu), oracle %.4f\n",
              share(all.in_right_room, all.in_found_rooms), all.in_right_room, all.in_found_rooms,
              share(all.use_correct, all.use_rooms), all.use_correct, all.use_rooms,
              share(all.use_oracle_correct, all.use_rooms));
  std::printf("  room use misses: %zu rooms not found, %zu rooms called corridors, %zu other\n", all.use_room_missing,
              all.use_called_corridor,
              all.use_rooms - all.use_correct - all.use_room_missing - all.use_called_corridor);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parse(argc, argv);
    setLinearAlgebraThreads(1);  // as the strata tool runs
    MapperOptions options;
    if (args.loops) options.loops.vocabulary = std::make_shared<const Vocabulary>(eval::simulatedVocabulary());
    std::vector<sim::SceneDescription> scenes;
    for (int i = args.first; i < args.first + args.buildings; ++i) {
      const std::string yaml = generatedBuildingYaml(i, args.seed, args.tiny);
      scenes.push_back(sim::parseScene(yaml, "building " + std::to_string(i)));
      if (!args.scenes_dir.empty()) {
        writeFileAtomically(args.scenes_dir + "/" + scenes.back().name + ".yaml",
                            [&](std::ostream& out) { out << yaml; });
      }
    }
    if (args.bound_only) {
      double sum = 0, worst = 1;
      for (const sim::SceneDescription& scene : scenes) {
        const double bound = iouBound(scene);
        std::printf("%-12s IoU bound %.3f\n", scene.name.c_str(), bound);
        sum += bound, worst = std::min(worst, bound);
      }
      if (!scenes.empty())
        std::printf("IoU bound over %zu buildings: mean %.4f   worst %.4f\n", scenes.size(), sum / scenes.size(),
                    worst);
      return 0;
    }
    std::printf("%-12s %5s %6s %9s %8s %8s %11s %8s %9s %9s %8s %10s %8s %8s\n", "building", "noise", "floors",
                "keyframes", "wall F1", "room F1", "found/true", "IoU med", "IoU bound", "ATE [m]", "ATE/odo",
                "obj/room", "use", "use orc");
    std::vector<Row> generated, builtin;
    for (int noise : args.noise) {
      for (const sim::SceneDescription& scene : scenes) {
        generated.push_back(measure(scene, noise, options));
        printRow(generated.back());
      }
    }
    if (args.builtin) {
      for (const char* name : {"small", "office", "tower"}) {
        builtin.push_back(measure(sim::sceneByNameOrPath(name), 1, options));
        printRow(builtin.back());
      }
    }
    for (int noise : args.noise) printSummary(generated, noise);
    std::vector<bench::StripGroup> groups;
    for (int noise : args.noise) {
      bench::StripGroup rooms{"rooms F1 x" + std::to_string(noise), {}}, iou{"IoU x" + std::to_string(noise), {}},
          objects{"obj in room x" + std::to_string(noise), {}}, use{"use x" + std::to_string(noise), {}};
      for (const Row& r : generated) {
        if (r.noise != noise) continue;
        rooms.values.push_back(r.rooms_f1);
        iou.values.push_back(r.iou);
        objects.values.push_back(r.objects_in_room);
        use.values.push_back(r.use);
      }
      groups.insert(groups.end(), {rooms, iou, objects, use});
    }
    if (!generated.empty()) {
      const std::string title =
          "bench/rooms: " + std::to_string(scenes.size()) + " generated buildings (dots: buildings, bar: mean)";
      bench::writeStripPlot(args.png, title, groups, 0, 1);
      std::printf("wrote %s\n", args.png.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rooms: %s\n", e.what());
    return 1;
  }
}
