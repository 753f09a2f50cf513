// k-means vocabularies on clusters with known centres, and the binary format on good, truncated and corrupted files.
#include "strata/place/vocabulary.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/place/batched_search.h"
#include "strata/place/vocabulary_io.h"

namespace strata {
namespace {

// 5 tight clusters of 40 points around the corners of a simplex (far apart), in 8 dimensions.
Descriptors clusters(std::uint64_t seed, Descriptors* centres) {
  Rng rng(seed);
  *centres = Descriptors::Zero(5, 8);
  for (int c = 0; c < 5; ++c) (*centres)(c, c) = 100;
  Descriptors x(200, 8);
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 8; ++j) x(i, j) = (*centres)(i % 5, j) + static_cast<float>(rng.normal(0, 1));
  }
  return x;
}

std::string path(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

std::string loadError(const std::string& file) {
  try {
    loadVocabulary(file);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(KMeans, FindsTheCentresOfSeparatedClusters) {
  Descriptors centres;
  const Descriptors x = clusters(1, &centres);
  KMeansOptions o;
  o.words = 5;
  o.graph_k = 3;
  const Vocabulary v = trainVocabulary(x, o);
  ASSERT_EQ(v.words.rows(), 5);
  for (int c = 0; c < 5; ++c) {
    float best = 1e30f;
    for (int w = 0; w < 5; ++w) best = std::min(best, squaredDistance(centres.row(c).data(), v.words.row(w).data(), 8));
    EXPECT_LT(best, 0.5f) << "cluster " << c;  // the mean of 40 points with unit noise
  }
  EXPECT_EQ(v.graph.nodes(), 5);
}

TEST(KMeans, ApproximateKMeansQuantizesAsWellAsExactKMeans) {
  // 25 clusters of 16 points on a 5 x 5 grid 20 apart (in 2 of 32 dimensions, unit noise in all): more words than
  // the graph's degree, so the assignment really searches the graph.
  Rng rng(1);
  Descriptors x(400, 32);
  for (int i = 0; i < 400; ++i) {
    for (int j = 0; j < 32; ++j) x(i, j) = static_cast<float>(rng.normal(0, 1));
    x(i, 0) += 20.0f * static_cast<float>(i % 5);
    x(i, 1) += 20.0f * static_cast<float>((i / 5) % 5);
  }
  auto error = [&](const Vocabulary& v) {
    const BatchedNearest nearest = nearestWordsBatched(x, v.words, 1);
    double sum = 0;
    for (float d : nearest.squared_distance) sum += d;
    return sum / static_cast<double>(x.rows());
  };
  KMeansOptions o;
  o.words = 25;
  o.graph_k = 4;
  o.iterations = 20;
  const double exact = error(trainVocabulary(x, o));
  o.graph_assignment_from = 2;  // always
  o.assignment_pool = 8;
  o.threads = 1;
  const Vocabulary approximate = trainVocabulary(x, o);
  EXPECT_LT(error(approximate), 1.05 * exact);
  EXPECT_LT(exact, 60.0);  // most clusters found: one word on two clusters would cost 100 for their points
  o.threads = 2;
  EXPECT_EQ(trainVocabulary(x, o).words, approximate.words);
}

TEST(KMeans, SameSeedSameWordsWhateverTheThreads) {
  Descriptors centres;
  const Descriptors x = clusters(2, &centres);
  KMeansOptions o;
  o.words = 12;
  o.threads = 1;
  const Vocabulary a = trainVocabulary(x, o);
  o.threads = 2;
  const Vocabulary b = trainVocabulary(x, o);
  EXPECT_EQ(a.words, b.words);
  o.seed = 3;
  EXPECT_NE(trainVocabulary(x, o).words, a.words);
  o.words = 500;
  EXPECT_THROW(trainVocabulary(x, o), InvalidArgument);
}

TEST(VocabularyFile, RoundTripsAndRejectsDamagedFiles) {
  Descriptors centres;
  KMeansOptions o;
  o.words = 20;
  Vocabulary v = trainVocabulary(clusters(4, &centres), o);
  for (std::size_t i = 0; i < v.idf.size(); ++i) v.idf[i] = 0.1f * static_cast<float>(i);
  const std::string good = path("strata_vocabulary.bin");
  saveVocabulary(v, good);
  const Vocabulary back = loadVocabulary(good);
  EXPECT_EQ(back.words, v.words);
  EXPECT_EQ(back.idf, v.idf);
  EXPECT_EQ(back.graph.offsets, v.graph.offsets);
  EXPECT_EQ(back.graph.neighbours, v.graph.neighbours);

  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  };
  EXPECT_NE(loadError(write("strata_trunc.bin", bytes.substr(0, bytes.size() / 2))).find("truncated"),
            std::string::npos);
  EXPECT_NE(loadError(write("strata_short.bin", bytes.substr(0, 10))).find("truncated"), std::string::npos);
  std::string flipped = bytes;
  flipped[100] ^= 0x40;
  EXPECT_NE(loadError(write("strata_flip.bin", flipped)).find("checksum"), std::string::npos);
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_NE(loadError(write("strata_magic.bin", magic)).find("bad magic"), std::string::npos);
  std::string newer = bytes;
  newer[8] = 9;
  EXPECT_NE(loadError(write("strata_newer.bin", newer)).find("version 9"), std::string::npos);
  EXPECT_THROW(loadVocabulary(path("strata_missing_vocabulary.bin")), IoError);
}

// Header sizes that would ask for more than the file holds are refused before anything is allocated, also when
// their products wrap around to the file's size.
TEST(VocabularyFile, HeaderSizesBeyondTheFileAreRefused) {
  Descriptors centres;
  KMeansOptions o;
  o.words = 20;
  const std::string good = path("strata_vocabulary_sizes.bin");
  saveVocabulary(trainVocabulary(clusters(4, &centres), o), good);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto patched = [&](std::size_t offset, auto value) {
    std::string b = bytes;
    std::memcpy(b.data() + offset, &value, sizeof value);
    const std::string file = path("strata_vocabulary_patched.bin");
    std::ofstream(file, std::ios::binary) << b;
    return file;
  };
  std::uint64_t edges;
  std::memcpy(&edges, bytes.data() + 24, 8);  // magic, version, words, dim, k, then the edge count
  // 2^62 more edges: 4 bytes each, 2^64 more bytes, the same size modulo 2^64.
  EXPECT_NE(loadError(patched(24, edges + (std::uint64_t{1} << 62))).find("disagree"), std::string::npos);
  EXPECT_NE(loadError(patched(12, std::uint32_t{1000000000})).find("1000000000 words"), std::string::npos);
  EXPECT_NE(loadError(patched(16, std::uint32_t{0xffffffff})).find("disagree"), std::string::npos);
}

// Found by the vocabulary fuzzer (fuzz/): a vocabulary whose words' graph has no edges read its empty neighbour list
// by copying 0 bytes to a null pointer, undefined behaviour that UBSan reports (make sanitize runs this test).
TEST(VocabularyFile, AVocabularyWithoutGraphEdgesRoundTrips) {
  Vocabulary v;
  v.words = Descriptors::Constant(3, 2, 0.5f);
  v.idf = {1.0f, 2.0f, 3.0f};
  v.graph.offsets = {0, 0, 0, 0};
  const std::string file = path("strata_vocabulary_no_edges.bin");
  saveVocabulary(v, file);
  const Vocabulary back = loadVocabulary(file);
  EXPECT_EQ(back.words, v.words);
  EXPECT_EQ(back.idf, v.idf);
  EXPECT_EQ(back.graph.offsets, v.graph.offsets);
  EXPECT_TRUE(back.graph.neighbours.empty());
}

}  // namespace strata
