// Writes the fuzz targets' seed corpora: `strata_fuzz_seeds DIR` fills DIR/<target>/ with small valid inputs made
// by Strata's own writers (so that the seeds follow the formats as they change), the built-in scenes, and the
// saved-map fixtures. scripts/fuzz.sh runs it before fuzzing.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "fuzz_support.h"
#include "hand_made_scene.h"
#include "strata/core/random.h"
#include "strata/graph/synthetic_pose_graph.h"
#include "strata/io/g2o.h"
#include "strata/io/scene_graph_json.h"
#include "strata/place/vocabulary.h"
#include "strata/place/vocabulary_io.h"
#include "strata/sim/scene.h"

namespace fs = std::filesystem;
using namespace strata;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void poseGraphSeeds(const fs::path& out) {
  write(out / "g2o" / "se2.g2o",
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0.1\nVERTEX_SE2 2 1 1 1.6\nFIX 0\n"
        "EDGE_SE2 0 1 1 0 0.1 500 0 0 500 0 5000\nEDGE_SE2 1 2 0 1 1.5 500 0 0 500 0 5000\n"
        "EDGE_SE2 2 0 -1 1 -1.6 50 1 0 50 0 500\n");
  SphereOptions sphere;
  sphere.rings = 2;
  sphere.poses_per_ring = 3;
  std::ostringstream g3;
  writeG2o(g3, makeSpherePoseGraph(sphere).graph);
  write(out / "g2o" / "se3.g2o", g3.str());
  write(out / "g2o" / "edges_only.g2o",
        "# no vertices: initialized from the edges\n"
        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 " +
            std::string("1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 ") + "1 0 0 1 0 1\n");
  write(out / "toro" / "toro.graph",
        "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0.1\nVERTEX2 2 1 1 1.6\n"
        "EDGE2 0 1 1 0 0.1 500 0 500 5000 0 0\nEDGE2 1 2 0 1 1.5 500 0 500 5000 0 0\n"
        "EDGE2 2 0 -1 1 -1.6 50 1 50 500 0 0\n");
}

void sceneSeeds(const fs::path& out) {
  for (const std::string& name : sim::builtinSceneNames())
    write(out / "scene" / (name + ".yaml"), sim::builtinSceneYaml(name));
}

void sceneGraphSeeds(const fs::path& out, const fs::path& fixtures) {
  testing::HandMadeScene scene;
  write(out / "scene_graph" / "hand_made.json", sceneGraphToJson(scene.g));
  for (const char* name : {"small_map.json", "small_map_v1.json"}) {
    write(out / "scene_graph" / name, slurp(fixtures / name));
  }
}

void vocabularySeeds(const fs::path& out, const std::string& scratch) {
  Rng rng(2);
  Descriptors floats(24, 4), bits(24, 16);
  for (int i = 0; i < floats.size(); ++i) floats.data()[i] = static_cast<float>(rng.uniform(0, 1));
  for (int i = 0; i < bits.size(); ++i) bits.data()[i] = rng.uniform(0, 1) < 0.5 ? 0.f : 1.f;
  KMeansOptions options;
  options.words = 6;
  options.graph_k = 2;
  options.threads = 1;
  saveVocabulary(trainVocabulary(floats, options), scratch + "/float.bin");
  options.kind = DescriptorKind::Binary;
  saveVocabulary(trainVocabulary(bits, options), scratch + "/binary.bin");
  const std::string v2 = slurp(scratch + "/float.bin");
  write(out / "vocabulary" / "float_v2.bin", v2);
  write(out / "vocabulary" / "binary_v2.bin", slurp(scratch + "/binary.bin"));
  // Version 1: the same without the descriptor kind (bytes 32-35), and its own checksum.
  std::string v1 = v2.substr(0, 32) + v2.substr(36);
  v1[8] = 1;
  const std::uint64_t sum = vocabularyChecksum(v1.data(), v1.size() - 8);
  v1.replace(v1.size() - 8, 8, reinterpret_cast<const char*>(&sum), 8);
  write(out / "vocabulary" / "float_v1.bin", v1);
}

void descriptorSeeds(const fs::path& out) {
  std::string fvecs;
  for (int record = 0; record < 3; ++record) {
    const std::int32_t d = 4;
    fvecs.append(reinterpret_cast<const char*>(&d), 4);
    for (int i = 0; i < d; ++i) {
      const float v = 0.25f * static_cast<float>(record + i);
      fvecs.append(reinterpret_cast<const char*>(&v), 4);
    }
  }
  write(out / "descriptors" / "three.fvecs", fvecs);
}

void datasetSeeds(const fs::path& out, const std::string& scratch) {
  const std::string dir = scratch + "/tiny";
  sim::writeDataset(dir, fuzz::tinyDataset());
  const std::pair<const char*, const char*> files[] = {
      {"dataset_info", "dataset.json"},           {"dataset_odometry", "odometry.tum"},
      {"dataset_scan", "scans/000000.ply"},       {"dataset_features", "features.bin"},
      {"dataset_detections", "detections.jsonl"}, {"dataset_truth", "groundtruth/world.json"}};
  for (const auto& [target, file] : files) write(out / target / fs::path(file).filename(), slurp(fs::path(dir) / file));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: strata_fuzz_seeds DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  const std::string scratch = fuzz::scratchDirectory("seeds");
  poseGraphSeeds(out);
  sceneSeeds(out);
  sceneGraphSeeds(out, STRATA_FIXTURE_DIR);
  vocabularySeeds(out, scratch);
  descriptorSeeds(out);
  datasetSeeds(out, scratch);
  std::cout << "seeds written to " << out.string() << "\n";
  return 0;
}
