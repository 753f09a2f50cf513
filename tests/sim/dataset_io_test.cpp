// Datasets on disk: the same scene and seed give the same bytes; the reader gives back exactly what was written.
#include <dirent.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/sim/dataset.h"
#include "strata/sim/simulator.h"

namespace strata::sim {
namespace {

std::string temporaryDirectory(const std::string& name) {
  return ::testing::TempDir() + "/strata_sim_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::string> listFiles(const std::string& dir, const std::string& prefix = "") {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string path = dir + "/" + name;
    if (e->d_type == DT_DIR) {
      for (const auto& f : listFiles(path, prefix + name + "/")) out.push_back(f);
    } else {
      out.push_back(prefix + name);
    }
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// True when both directories hold the same files with the same bytes.
bool sameTree(const std::string& a, const std::string& b) {
  const auto fa = listFiles(a), fb = listFiles(b);
  if (fa != fb || fa.empty()) return false;
  for (const auto& f : fa) {
    if (slurp(a + "/" + f) != slurp(b + "/" + f)) return false;
  }
  return true;
}

SceneDescription small(std::uint64_t seed) {
  SceneDescription s = parseScene(builtinSceneYaml("small"), "small");
  s.seed = seed;
  s.people.count = 2;
  return s;
}

// Reading the dataset with `content` in place of one of its files is a ParseError naming the file and the problem;
// the file is put back after.
void expectProblemIn(const std::string& dir, const std::string& file, const std::string& content,
                     const std::string& problem) {
  const std::string original = slurp(dir + "/" + file);
  {
    std::ofstream out(dir + "/" + file, std::ios::binary | std::ios::trunc);
    out << content;
  }
  try {
    readDataset(dir);
    ADD_FAILURE() << file << ": expected a ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/" + file, std::ios::binary | std::ios::trunc) << original;
}

}  // namespace

TEST(DatasetIo, SameSceneAndSeedGiveIdenticalBytesAndOtherSeedsDiffer) {
  const std::string a = temporaryDirectory("a"), b = temporaryDirectory("b"), c = temporaryDirectory("c");
  writeDataset(a, simulate(small(5)).dataset);
  writeDataset(b, simulate(small(5)).dataset);
  writeDataset(c, simulate(small(6)).dataset);
  EXPECT_TRUE(sameTree(a, b));
  EXPECT_NE(slurp(a + "/groundtruth/world.json"), slurp(c + "/groundtruth/world.json"));
  EXPECT_NE(slurp(a + "/features.bin"), slurp(c + "/features.bin"));
}

TEST(DatasetIo, ReaderGivesBackExactlyWhatWasWritten) {
  const Dataset original = simulate(small(3)).dataset;
  const std::string a = temporaryDirectory("rt_a"), b = temporaryDirectory("rt_b");
  writeDataset(a, original);
  const Dataset read = readDataset(a);
  writeDataset(b, read);
  EXPECT_TRUE(sameTree(a, b));
  // And field by field, where it matters most.
  ASSERT_EQ(read.timestamps, original.timestamps);
  ASSERT_EQ(read.features.size(), original.features.size());
  for (std::size_t i = 0; i < read.features.size(); i += 97) {
    EXPECT_EQ(read.features[i].descriptor, original.features[i].descriptor);
    EXPECT_EQ(read.features[i].u, original.features[i].u);
    EXPECT_EQ(read.features[i].landmark, original.features[i].landmark);
  }
  ASSERT_EQ(read.scans.size(), original.scans.size());
  EXPECT_EQ(read.scans[10].points, original.scans[10].points);
  EXPECT_EQ(read.scans[10].instances, original.scans[10].instances);
  for (std::size_t k = 0; k < read.odometry.size(); ++k) {
    EXPECT_EQ(read.odometry[k].translation(), original.odometry[k].translation());
    EXPECT_EQ(read.odometry[k].rotation().quaternion().coeffs(), original.odometry[k].rotation().quaternion().coeffs());
  }
  ASSERT_TRUE(read.truth);
  EXPECT_EQ(read.truth->revisits, original.truth->revisits);
  EXPECT_EQ(read.truth->planes.size(), original.truth->planes.size());
  EXPECT_EQ(read.truth->planes[3].d, original.truth->planes[3].d);
  EXPECT_EQ(read.detections.size(), original.detections.size());
  EXPECT_EQ(read.detections[0].probabilities, original.detections[0].probabilities);
  EXPECT_GT(original.info.detection_position_noise, 0);
  EXPECT_EQ(read.info.detection_position_noise, original.info.detection_position_noise);
  EXPECT_EQ(read.info.detection_size_noise, original.info.detection_size_noise);
}

TEST(DatasetIo, RecordingsWithoutGroundTruthRead) {
  Dataset d = simulate(small(2)).dataset;
  d.truth.reset();
  const std::string dir = temporaryDirectory("no_truth");
  writeDataset(dir, d);
  const Dataset read = readDataset(dir);
  EXPECT_FALSE(read.truth);
  EXPECT_EQ(read.features.size(), d.features.size());
}

TEST(DatasetIo, DamagedFilesNameTheFileAndProblem) {
  const std::string dir = temporaryDirectory("damaged");
  writeDataset(dir, simulate(small(2)).dataset);
  {
    std::ofstream out(dir + "/odometry.tum", std::ios::app);
    out << "12.5 1 2 3 0 0 0\n";
  }
  try {
    readDataset(dir);
    FAIL() << "expected a ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("odometry.tum:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("8 numbers"), std::string::npos) << e.what();
  }
  const std::string features = slurp(dir + "/features.bin");
  {
    std::ofstream out(dir + "/features.bin", std::ios::binary | std::ios::trunc);
    out << features.substr(0, features.size() - 7);
  }
  EXPECT_THROW(readDataset(dir), ParseError);
  EXPECT_THROW(readDataset(dir + "/missing"), IoError);
}

// Counts in a file's header that ask for more than the file holds are refused before anything is allocated, also
// when their product wraps around to the file's size, and a count that is no number is named.
TEST(DatasetIo, CountsBeyondTheFileAreRefused) {
  const std::string dir = temporaryDirectory("counts");
  writeDataset(dir, simulate(small(3)).dataset);
  auto expectProblem = [&](const std::string& file, const std::string& content, const std::string& problem) {
    expectProblemIn(dir, file, content, problem);
  };
  // features.bin: magic, version, descriptor size, then the count; 2^62 more records of 540 bytes are 135 * 2^64
  // more bytes, the same size modulo 2^64.
  std::string features = slurp(dir + "/features.bin");
  std::uint64_t count;
  std::memcpy(&count, features.data() + 16, 8);
  count += std::uint64_t{1} << 62;
  std::memcpy(features.data() + 16, &count, 8);
  expectProblem("features.bin", features, "features");
  const std::string scan = slurp(dir + "/scans/000000.ply");
  const std::size_t at = scan.find("element vertex ") + 15, end = scan.find('\n', at);
  auto withCount = [&](const std::string& text) { return scan.substr(0, at) + text + scan.substr(end); };
  expectProblem("scans/000000.ply", withCount("1000000000000"), "1000000000000 points");
  expectProblem("scans/000000.ply", withCount("99999999999999999999999"), "is not a count of points");
  expectProblem("scans/000000.ply", withCount("many"), "'many' is not a count of points");
  EXPECT_NO_THROW(readDataset(dir));  // every file put back
}

// Found by the dataset fuzzers (fuzz/): a number beyond a double's range in a JSON file escaped as nlohmann-json's
// out_of_range instead of naming the file.
TEST(DatasetIo, NumbersBeyondADoubleAreRefused) {
  const std::string dir = temporaryDirectory("huge_numbers");
  writeDataset(dir, simulate(small(4)).dataset);
  std::string info = slurp(dir + "/dataset.json");
  const std::size_t seed = info.find("\"seed\": ");
  ASSERT_NE(seed, std::string::npos);
  info.insert(seed + 8, "1.7e43296, \"was\": ");
  expectProblemIn(dir, "dataset.json", info, "not valid JSON");
  expectProblemIn(dir, "detections.jsonl", "{\"keyframe\": 1e99999}\n", "detections.jsonl:1: not valid JSON");
  expectProblemIn(dir, "groundtruth/world.json", "{\"building_yaw\": -4e400}", "not valid JSON");
  EXPECT_NO_THROW(readDataset(dir));
}

// Found by the dataset fuzzers in CI (fuzz/): a point of a room's footprint that is not two numbers escaped as
// nlohmann-json's type_error; a count given as a float beyond an integer's range was converted with undefined
// behaviour.
TEST(DatasetIo, FieldsOfTheWrongTypeOrRangeAreNamed) {
  const std::string dir = temporaryDirectory("wrong_types");
  writeDataset(dir, simulate(small(4)).dataset);
  std::string world = slurp(dir + "/groundtruth/world.json");
  const std::size_t footprint = world.find("\"footprint\": [");
  ASSERT_NE(footprint, std::string::npos);
  world.insert(footprint + 14, "[\"a\", 1], ");
  expectProblemIn(dir, "groundtruth/world.json", world, "a point needs 2 numbers");
  std::string info = slurp(dir + "/dataset.json");
  const std::size_t keyframes = info.find("\"keyframes\": ");
  ASSERT_NE(keyframes, std::string::npos);
  expectProblemIn(dir, "dataset.json",
                  info.substr(0, keyframes + 13) + "1e300, \"was\": " + info.substr(keyframes + 13),
                  "field 'keyframes' has the wrong type or a number out of range");
  expectProblemIn(dir, "detections.jsonl", "{\"keyframe\": -1}\n", "field 'keyframe' has the wrong type or a number");
  EXPECT_NO_THROW(readDataset(dir));
}

}  // namespace strata::sim
