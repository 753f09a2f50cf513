// Binary descriptors as bit vectors: packing, Hamming distances through the float code, k-majority on clusters with
// known centres, the ratio test in Hamming distance, and binary vocabulary files (packed, version 1 still read).
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/place/batched_search.h"
#include "strata/place/loop_detector.h"
#include "strata/place/vocabulary.h"
#include "strata/place/vocabulary_io.h"

namespace strata {
namespace {

Descriptors randomBits(int rows, int bits, Rng& rng) {
  Descriptors x(rows, bits);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < bits; ++j) x(i, j) = rng.uniform(0, 1) < 0.5 ? 0.0f : 1.0f;
  }
  return x;
}

int hamming(const Descriptors& a, int i, const Descriptors& b, int j) {
  int n = 0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) n += a(i, c) != b(j, c);
  return n;
}

// `per_cluster` copies of each centre with every bit flipped with probability `flip`.
Descriptors noisyCopies(const Descriptors& centres, int per_cluster, double flip, Rng& rng) {
  Descriptors x(centres.rows() * per_cluster, centres.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const float bit = centres(i % centres.rows(), j);
      x(i, j) = rng.uniform(0, 1) < flip ? 1.0f - bit : bit;
    }
  }
  return x;
}

std::string tempPath(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The format's checksum, written out here so that a hand-made version 1 file can carry a valid one.
std::uint64_t fnv1a64(const std::string& data) {
  std::uint64_t h = 1469598103934665603ULL;
  std::size_t i = 0;
  for (; i + 8 <= data.size(); i += 8) {
    std::uint64_t word;
    std::memcpy(&word, data.data() + i, 8);
    h = (h ^ word) * 1099511628211ULL;
  }
  for (; i < data.size(); ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ULL;
  return h;
}

}  // namespace

TEST(BinaryDescriptors, PackAndUnpackAreInverseAndDistancesAreHamming) {
  const std::uint8_t bytes[4] = {0x01, 0x80, 0xFF, 0x00};
  const Descriptors bits = unpackBits(bytes, 2, 2);
  ASSERT_EQ(bits.cols(), 16);
  EXPECT_EQ(bits(0, 0), 1.0f);   // least significant bit first
  EXPECT_EQ(bits(0, 15), 1.0f);  // 0x80 of the second byte
  EXPECT_EQ(bits.row(0).sum(), 2.0f);
  EXPECT_EQ(bits.row(1).sum(), 8.0f);
  EXPECT_EQ(packBits(bits), std::vector<std::uint8_t>(bytes, bytes + 4));
  Rng rng(3);
  const Descriptors x = randomBits(20, 256, rng);
  EXPECT_EQ(unpackBits(packBits(x).data(), 20, 32), x);
  for (int i = 1; i < 20; ++i)
    EXPECT_EQ(squaredDistance(x.row(0).data(), x.row(i).data(), 256), static_cast<float>(hamming(x, 0, x, i)));
  const BatchedNearest nearest = nearestWordsBatched(x.bottomRows(5), x.topRows(15), 1);
  for (int i = 0; i < 5; ++i) {
    int best = 1 << 30;
    for (int w = 0; w < 15; ++w) best = std::min(best, hamming(x, 15 + i, x, w));
    EXPECT_EQ(nearest.squared_distance[i], static_cast<float>(best));
  }
  EXPECT_THROW(packBits(Descriptors::Constant(1, 12, 1.0f)), InvalidArgument);  // not whole bytes
  EXPECT_THROW(packBits(Descriptors::Constant(1, 8, 0.5f)), InvalidArgument);
}

TEST(BinaryDescriptors, RatioTestIsInHammingDistance) {
  // Hamming 10 to the nearest and 12 to the second: ratio 0.83, which passes 0.9 and fails 0.8 in Hamming; in the
  // Euclidean distance of the bits (sqrt 10 / sqrt 12 = 0.91) it would fail both.
  Descriptors train = Descriptors::Zero(2, 64), query = Descriptors::Zero(1, 64);
  for (int j = 0; j < 10; ++j) train(0, j) = 1;
  for (int j = 10; j < 22; ++j) train(1, j) = 1;
  EXPECT_EQ(matchByRatio(query, train, 0.9f, DescriptorKind::Binary), std::vector<int>{0});
  EXPECT_EQ(matchByRatio(query, train, 0.8f, DescriptorKind::Binary), std::vector<int>{-1});
  EXPECT_EQ(matchByRatio(query, train, 0.9f, DescriptorKind::Float), std::vector<int>{-1});
}

TEST(KMajority, RecoversTheCentresOfNoisyBitClustersExactly) {
  Rng rng(11);
  const Descriptors centres = randomBits(6, 256, rng);
  const Descriptors x = noisyCopies(centres, 30, 0.1, rng);
  KMeansOptions o;
  o.words = 6;
  o.kind = DescriptorKind::Binary;
  o.graph_k = 3;
  const Vocabulary v = trainVocabulary(x, o);
  EXPECT_EQ(v.kind, DescriptorKind::Binary);
  EXPECT_TRUE(isBitVectorSet(v.words));
  for (int c = 0; c < 6; ++c) {
    int best = 1 << 30;
    for (int w = 0; w < 6; ++w) best = std::min(best, hamming(centres, c, v.words, w));
    EXPECT_EQ(best, 0) << "centre " << c;  // the majority of 30 copies with 10% flips is the centre
  }
  KMeansOptions floats = o;
  floats.kind = DescriptorKind::Float;
  EXPECT_FALSE(isBitVectorSet(trainVocabulary(x, floats).words));  // means are fractions: why k-majority exists
  EXPECT_THROW(trainVocabulary(Descriptors::Constant(10, 8, 0.5f),
                               [] {
                                 KMeansOptions b;
                                 b.words = 2;
                                 b.kind = DescriptorKind::Binary;
                                 return b;
                               }()),
               InvalidArgument);
}

TEST(BinaryVocabularyFile, StoresPackedBitsAndRoundTrips) {
  Rng rng(5);
  KMeansOptions o;
  o.words = 40;
  o.kind = DescriptorKind::Binary;
  const Vocabulary v = trainVocabulary(noisyCopies(randomBits(40, 256, rng), 5, 0.05, rng), o);
  const std::string file = tempPath("strata_binary_vocabulary.bin");
  saveVocabulary(v, file);
  const Vocabulary back = loadVocabulary(file);
  EXPECT_EQ(back.kind, DescriptorKind::Binary);
  EXPECT_EQ(back.words, v.words);
  EXPECT_EQ(back.graph.neighbours, v.graph.neighbours);
  Vocabulary as_floats = v;
  as_floats.kind = DescriptorKind::Float;
  saveVocabulary(as_floats, tempPath("strata_float_vocabulary.bin"));
  // 32 bytes a word instead of 1,024.
  EXPECT_EQ(readAll(tempPath("strata_float_vocabulary.bin")).size() - readAll(file).size(), 40u * (1024 - 32));
  std::string bytes = readAll(file);
  bytes[32] = 7;  // the kind field, after magic, version, words, dimension, k and edges
  std::ofstream(tempPath("strata_kind.bin"), std::ios::binary) << bytes;
  try {
    loadVocabulary(tempPath("strata_kind.bin"));
    ADD_FAILURE() << "an unknown kind should not load";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("kind 7"), std::string::npos) << e.what();
  }
}

TEST(VocabularyFile, ReadsVersionOne) {
  Vocabulary v;
  v.words = Descriptors::Random(3, 4);
  v.idf = {0.5f, 1.0f, 2.0f};
  v.graph.k = 1;
  v.graph.offsets = {0, 1, 2, 3};
  v.graph.neighbours = {1, 0, 1};
  saveVocabulary(v, tempPath("strata_v2.bin"));
  // Version 1 is version 2 without the kind field (bytes 32 to 36) and with its own checksum.
  std::string bytes = readAll(tempPath("strata_v2.bin"));
  bytes = bytes.substr(0, 32) + bytes.substr(36, bytes.size() - 36 - 8);
  bytes[8] = 1;
  const std::uint64_t sum = fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&sum), 8);
  std::ofstream(tempPath("strata_v1.bin"), std::ios::binary) << bytes;
  const Vocabulary back = loadVocabulary(tempPath("strata_v1.bin"));
  EXPECT_EQ(back.kind, DescriptorKind::Float);
  EXPECT_EQ(back.words, v.words);
  EXPECT_EQ(back.idf, v.idf);
}

TEST(LoopDetector, RefusesFeaturesOfAnotherKind) {
  Rng rng(2);
  KMeansOptions o;
  o.words = 8;
  o.kind = DescriptorKind::Binary;
  const Vocabulary v = trainVocabulary(randomBits(40, 256, rng), o);
  LoopDetector detector(v);
  ImageFeatures sift;
  sift.descriptors = Descriptors::Zero(3, 128);
  EXPECT_THROW(detector.lookUp(sift), InvalidArgument);
  ImageFeatures short_bits;
  short_bits.kind = DescriptorKind::Binary;
  short_bits.descriptors = Descriptors::Zero(3, 128);
  EXPECT_THROW(detector.lookUp(short_bits), InvalidArgument);
}

}  // namespace strata
