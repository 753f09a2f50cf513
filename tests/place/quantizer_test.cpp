// Quantizers on cases with known answers, the k-NN graph, and the Texmex readers on good and malformed files.
#include "strata/place/quantizer.h"

#include <algorithm>
#include <array>
#include <limits>
#include <tuple>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/place/batched_search.h"

namespace strata {
namespace {

Descriptors randomPoints(int n, int dim, std::uint64_t seed) {
  Rng rng(seed);
  Descriptors d(n, dim);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < dim; ++j) d(i, j) = static_cast<float>(rng.normal(0, 1));
  }
  return d;
}

}  // namespace

TEST(KnnGraph, ExactNeighboursOnALine) {
  Descriptors line(6, 1);
  line << 0, 1, 3, 6, 10, 15;  // gaps 1, 2, 3, 4, 5
  const KnnGraph g = buildKnnGraphExact(line, 2, 2);
  ASSERT_EQ(g.nodes(), 6);
  EXPECT_EQ(std::vector<int>(g.of(0), g.of(0) + 2), (std::vector<int>{1, 2}));
  EXPECT_EQ(std::vector<int>(g.of(3), g.of(3) + 2), (std::vector<int>{2, 4}));
  EXPECT_EQ(std::vector<int>(g.of(5), g.of(5) + 2), (std::vector<int>{4, 3}));
  // With reverse edges: node 5 is nobody's neighbour but 4's and 3's... and gains no one; node 0 gains 1's reverse.
  const KnnGraph both = withReverseEdges(line, g, 3);
  EXPECT_EQ(std::vector<int>(both.of(0), both.of(0) + both.degree(0)), (std::vector<int>{1, 2}));
  EXPECT_EQ(std::vector<int>(both.of(2), both.of(2) + both.degree(2)), (std::vector<int>{1, 0, 3}));  // cut at 3
  EXPECT_THROW(buildKnnGraphExact(line, 6), InvalidArgument);
  EXPECT_THROW(buildKnnGraphExact(line, 0), InvalidArgument);
}

// NN-descent finds most of the exact neighbours (Dong et al. report about 0.9 recall and more at these sizes).
TEST(KnnGraph, ApproximateBuildRecallsTheExactNeighbours) {
  const Descriptors points = randomPoints(2000, 16, 13);
  const KnnGraph exact = buildKnnGraphExact(points, 10);
  const KnnGraph approximate = buildKnnGraphApproximate(points, 10, 7);
  ASSERT_EQ(approximate.nodes(), 2000);
  std::size_t found = 0;
  for (int i = 0; i < 2000; ++i) {
    ASSERT_EQ(approximate.degree(i), 10);
    const std::vector<int> truth(exact.of(i), exact.of(i) + 10);
    for (int e = 0; e < 10; ++e) found += std::count(truth.begin(), truth.end(), approximate.of(i)[e]);
  }
  EXPECT_GT(static_cast<double>(found) / (2000 * 10), 0.9);
  const KnnGraph again = buildKnnGraphApproximate(points, 10, 7);
  EXPECT_EQ(again.neighbours, approximate.neighbours);
}

TEST(LinearScan, ReturnsTheNearestWordAndCountsEveryWord) {
  const Descriptors words = randomPoints(50, 8, 1);
  const Descriptors queries = randomPoints(20, 8, 2);
  const LinearScanQuantizer linear(words);
  for (int q = 0; q < queries.rows(); ++q) {
    const Quantized r = linear.quantize(queries.row(q).data());
    EXPECT_EQ(r.distance_computations, 50);
    for (int w = 0; w < words.rows(); ++w) {
      EXPECT_LE(r.squared_distance, squaredDistance(queries.row(q).data(), words.row(w).data(), 8));
    }
  }
}

TEST(BatchedSearch, AgreesWithTheLinearScan) {
  const Descriptors words = randomPoints(300, 32, 11);
  const Descriptors queries = randomPoints(2500, 32, 12);  // more than one block of queries
  const BatchedNearest batched = nearestWordsBatched(queries, words, 2);
  const LinearScanQuantizer linear(words);
  for (int q = 0; q < queries.rows(); ++q) {
    const Quantized exact = linear.quantize(queries.row(q).data());
    EXPECT_EQ(batched.word[q], exact.word) << q;
    EXPECT_NEAR(batched.squared_distance[q], exact.squared_distance, 1e-3f * (1 + exact.squared_distance));
  }
}

TEST(BatchedSearch, RatioTestKeepsOnlyDistinctiveMatches) {
  Descriptors train(3, 2), queries(2, 2);
  train << 0, 0, 10, 0, 10.5f, 0;
  queries << 0.5f, 0, 10.25f, 0;  // the first is distinctive, the second sits midway between two train points
  EXPECT_EQ(matchByRatio(queries, train, 0.8f), (std::vector<int>{0, -1}));
  const RatioMatches both = ratioMatches(queries, train, 0.8f);
  EXPECT_EQ(both.match, (std::vector<int>{0, -1}));
  EXPECT_EQ(both.nearest, (std::vector<int>{0, 1}));  // the ambiguous one still has a nearest row
  EXPECT_EQ(ratioMatches(queries, train.topRows(1)).nearest, (std::vector<int>{0, 0}));
  EXPECT_EQ(ratioMatches(queries, train.topRows(1)).match, (std::vector<int>{-1, -1}));  // no second to compare
}

// On a complete graph one greedy step sees every word: GNNS must be exact.
TEST(Gnns, IsExactOnACompleteGraph) {
  const Descriptors words = randomPoints(12, 4, 3);
  const Descriptors queries = randomPoints(30, 4, 4);
  const KnnGraph complete = buildKnnGraphExact(words, 11);
  GnnsOptions o;
  o.restarts = 1;
  o.expansions = 11;
  const GnnsQuantizer gnns(words, complete, o);
  const LinearScanQuantizer linear(words);
  for (int q = 0; q < queries.rows(); ++q) {
    EXPECT_EQ(gnns.quantize(queries.row(q).data(), {-1, static_cast<std::uint64_t>(q)}).word,
              linear.quantize(queries.row(q).data()).word);
  }
}

// Points on a line with their 2-NN graph: distance to a query is unimodal along the chain, so one greedy descent
// from anywhere reaches the exact word.
TEST(Gnns, DescendsToTheExactWordOnAChain) {
  Descriptors line(40, 1);
  for (int i = 0; i < 40; ++i) line(i, 0) = static_cast<float>(i * i % 7 + 7 * i);  // increasing, uneven gaps
  const KnnGraph g = buildKnnGraphExact(line, 2);
  GnnsOptions o;
  o.restarts = 1;
  o.steps = 100;
  const GnnsQuantizer gnns(line, g, o);
  const LinearScanQuantizer linear(line);
  for (float x = -5; x < 300; x += 3.7f) {
    for (std::uint64_t seed = 0; seed < 5; ++seed)
      EXPECT_EQ(gnns.quantize(&x, {-1, seed}).word, linear.quantize(&x).word) << x;
  }
}

TEST(Sgnns, StartingAtTheAnswerCostsOneStep) {
  const Descriptors words = randomPoints(200, 16, 5);
  const KnnGraph g = buildKnnGraphExact(words, 10);
  const GnnsQuantizer sgnns(words, g);
  const LinearScanQuantizer linear(words);
  const Descriptors queries = randomPoints(10, 16, 6);
  for (int q = 0; q < queries.rows(); ++q) {
    const int exact = linear.quantize(queries.row(q).data()).word;
    const Quantized r = sgnns.quantize(queries.row(q).data(), {exact, 1});
    EXPECT_EQ(r.word, exact);
    EXPECT_LE(r.distance_computations, 1 + sgnns.options().expansions);
  }
}

TEST(Sgnns, AWeakStartSearchesWithItsOwnPool) {
  const Descriptors words = randomPoints(300, 16, 7);
  const KnnGraph g = buildKnnGraphExact(words, 10);
  GnnsOptions o;
  o.restarts = 1;
  o.steps = 1000;
  o.seeded_pool = 1;
  o.weak_seed_pool = 24;
  const GnnsQuantizer sgnns(words, g, o);
  const LinearScanQuantizer linear(words);
  const Descriptors queries = randomPoints(40, 16, 8);
  long strong = 0, weak = 0;
  int weak_exact = 0;
  for (int q = 0; q < queries.rows(); ++q) {
    const int start = (q * 37) % 300;  // an unrelated start: the weak search must recover from it
    strong += sgnns.quantize(queries.row(q).data(), {start, 1, false}).distance_computations;
    const Quantized r = sgnns.quantize(queries.row(q).data(), {start, 1, true});
    weak += r.distance_computations;
    weak_exact += r.word == linear.quantize(queries.row(q).data()).word;
  }
  EXPECT_GT(weak, 2 * strong);  // a pool of 24 expands far more than a pool of 1
  EXPECT_GE(weak_exact, 36);
  o.weak_seed_pool = -1;
  EXPECT_THROW(GnnsQuantizer(words, g, o), InvalidArgument);
}

// The descent as quantizer.h states it, written plainly (a sorted pool, every distance through squaredDistance),
// for runs without entry words: the quantizer's cache-line records, prefetching, branch-free bookkeeping and SIMD
// kernel must give the same word, distance bits and count.
Quantized referenceDescent(const Descriptors& words, const KnnGraph& graph, const GnnsOptions& o, const float* q,
                           const QuantizeHint& hint) {
  const int n = static_cast<int>(words.rows()), dim = static_cast<int>(words.cols());
  std::vector<float> known(n, -1);
  Quantized out;
  out.squared_distance = std::numeric_limits<float>::infinity();
  auto distanceTo = [&](int w) {
    if (known[w] < 0) {
      known[w] = squaredDistance(q, words.row(w).data(), dim);
      ++out.distance_computations;
    }
    return known[w];
  };
  const bool seeded = hint.start_word >= 0;
  const int pool_size = seeded && (hint.weak ? o.weak_seed_pool : o.seeded_pool) > 0
                            ? (hint.weak ? o.weak_seed_pool : o.seeded_pool)
                            : o.pool;
  for (int r = 0; r < (seeded ? o.seeded_restarts : o.restarts); ++r) {
    const int start = seeded && r == 0 ? hint.start_word : static_cast<int>(splitMix64(hint.seed * 1000003ULL + r) % n);
    std::vector<std::tuple<float, int, bool>> pool{{distanceTo(start), start, false}};
    for (int t = 0; t < o.steps; ++t) {
      auto next = std::find_if(pool.begin(), pool.end(), [](const auto& e) { return !std::get<2>(e); });
      if (next == pool.end()) break;
      std::get<2>(*next) = true;
      const int from = std::get<1>(*next);
      for (int e = 0; e < std::min(o.expansions, graph.degree(from)); ++e) {
        const int w = graph.of(from)[e];
        if (known[w] >= 0) continue;
        const float d = distanceTo(w);
        auto at = std::upper_bound(pool.begin(), pool.end(), d, [](float x, const auto& p) { return x < std::get<0>(p); });
        pool.insert(at, {d, w, false});
        if (static_cast<int>(pool.size()) > pool_size) pool.pop_back();
      }
    }
    if (std::get<0>(pool.front()) < out.squared_distance) {
      out.squared_distance = std::get<0>(pool.front());
      out.word = std::get<1>(pool.front());
    }
  }
  return out;
}

TEST(Gnns, AnswersAsThePlainDescentDoes) {
  const Descriptors words = randomPoints(3000, 128, 21);  // SIFT's dimension: the SIMD kernels' main loop
  const KnnGraph graph = diversified(words, withReverseEdges(words, buildKnnGraphApproximate(words, 12, 3), 24), 24);
  const Descriptors queries = randomPoints(60, 128, 22);
  const LinearScanQuantizer linear(words);
  for (const auto& [restarts, pool, seeded_pool, weak_pool] :
       std::vector<std::array<int, 4>>{{1, 1, 0, 0}, {1, 16, 2, 8}, {3, 8, 1, 0}, {2, 32, 4, 32}}) {
    GnnsOptions o;
    o.restarts = restarts;
    o.seeded_restarts = restarts;
    o.pool = pool;
    o.seeded_pool = seeded_pool;
    o.weak_seed_pool = weak_pool;
    o.expansions = 20;
    o.steps = 200;
    const GnnsQuantizer gnns(words, graph, o);
    for (int q = 0; q < queries.rows(); ++q) {
      const float* x = queries.row(q).data();
      for (const QuantizeHint& hint : {QuantizeHint{-1, static_cast<std::uint64_t>(q)},
                                       QuantizeHint{q * 37 % 3000, 5, false}, QuantizeHint{q * 11 % 3000, 6, true}}) {
        const Quantized want = referenceDescent(words, graph, o, x, hint), got = gnns.quantize(x, hint);
        ASSERT_EQ(got.word, want.word) << "pool " << pool << " query " << q;
        ASSERT_EQ(got.squared_distance, want.squared_distance);
        ASSERT_EQ(got.distance_computations, want.distance_computations);
      }
    }
  }
}

// Entry words: the descent starts from the nearest of them, so a query at an entry word is answered with that word
// from the first distances, and every entry word is counted once.
TEST(Gnns, EntryWordsStartNearTheQuery) {
  const Descriptors words = randomPoints(2000, 16, 23);
  const KnnGraph graph = withReverseEdges(words, buildKnnGraphExact(words, 8), 16);
  GnnsOptions o;
  o.restarts = 1;
  o.pool = 4;
  o.entry_words = 50;  // words 0, 40, 80, ...
  o.steps = 1;         // one expansion: only the start's neighbours besides the entry words
  const GnnsQuantizer gnns(words, graph, o);
  for (int entry = 0; entry < 2000; entry += 40) {
    const Quantized r = gnns.quantize(words.row(entry).data(), {-1, 1});
    EXPECT_EQ(r.word, entry);
    EXPECT_EQ(r.squared_distance, 0.0f);
    EXPECT_LE(r.distance_computations, 50 + graph.degree(entry));
    EXPECT_GE(r.distance_computations, 50);
  }
  // More accurate than random starts on the same budget of steps, over queries near the words.
  GnnsOptions random = o;
  random.entry_words = 0;
  random.steps = 5;
  o.steps = 5;
  const GnnsQuantizer from_entries(words, graph, o), from_random(words, graph, random);
  const LinearScanQuantizer linear(words);
  const Descriptors queries = randomPoints(300, 16, 24);
  int entries_right = 0, random_right = 0;
  for (int q = 0; q < queries.rows(); ++q) {
    const int exact = linear.quantize(queries.row(q).data()).word;
    entries_right += from_entries.quantize(queries.row(q).data(), {-1, static_cast<std::uint64_t>(q)}).word == exact;
    random_right += from_random.quantize(queries.row(q).data(), {-1, static_cast<std::uint64_t>(q)}).word == exact;
  }
  EXPECT_GT(entries_right, random_right);
  o.entry_words = -1;
  EXPECT_THROW(GnnsQuantizer(words, graph, o), InvalidArgument);
}

TEST(Gnns, SameSeedSameAnswerAndRejectsAMismatchedGraph) {
  const Descriptors words = randomPoints(300, 8, 7);
  const KnnGraph g = buildKnnGraphExact(words, 8);
  const GnnsQuantizer gnns(words, g);
  const Descriptors q = randomPoints(1, 8, 8);
  const Quantized a = gnns.quantize(q.data(), {-1, 42}), b = gnns.quantize(q.data(), {-1, 42});
  EXPECT_EQ(a.word, b.word);
  EXPECT_EQ(a.distance_computations, b.distance_computations);
  const Descriptors fewer = randomPoints(10, 8, 9);
  EXPECT_THROW(GnnsQuantizer(fewer, g), InvalidArgument);
  GnnsOptions bad;
  bad.restarts = 0;
  EXPECT_THROW(GnnsQuantizer(words, g, bad), InvalidArgument);
  // An empty vocabulary has no word to start a descent from (its restarts would divide by zero).
  const Descriptors none(0, 8);
  EXPECT_THROW(GnnsQuantizer(none, KnnGraph{}, GnnsOptions{}), InvalidArgument);
}

namespace {

std::string writeBytes(const std::string& name, const std::vector<std::int32_t>& words) {
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(words.data()), static_cast<std::streamsize>(words.size() * 4));
  return path;
}

std::int32_t asInt(float f) {
  std::int32_t i;
  std::memcpy(&i, &f, 4);
  return i;
}

std::string parseErrorOf(const std::string& path) {
  try {
    readFvecs(path);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Fvecs, ReadsRecordsAndRejectsMalformedFiles) {
  const std::string good = writeBytes("strata_good.fvecs", {2, asInt(1.5f), asInt(-2), 2, asInt(3), asInt(4)});
  const Descriptors d = readFvecs(good);
  ASSERT_EQ(d.rows(), 2);
  ASSERT_EQ(d.cols(), 2);
  EXPECT_EQ(d(0, 0), 1.5f);
  EXPECT_EQ(d(1, 1), 4.0f);
  EXPECT_NE(
      parseErrorOf(writeBytes("strata_trunc.fvecs", {2, asInt(1), asInt(2), 2, asInt(3)})).find("record 2: truncated"),
      std::string::npos);
  EXPECT_NE(parseErrorOf(writeBytes("strata_dim.fvecs", {2, asInt(1), asInt(2), 3, 0, 0, 0})).find("differs"),
            std::string::npos);
  EXPECT_NE(parseErrorOf(writeBytes("strata_neg.fvecs", {-4})).find("not valid"), std::string::npos);
  EXPECT_NE(parseErrorOf(writeBytes("strata_empty.fvecs", {})).find("no records"), std::string::npos);
  EXPECT_THROW(readFvecs("/nonexistent/strata.fvecs"), IoError);
  const auto ivecs = readIvecs(writeBytes("strata_good.ivecs", {3, 7, 8, 9}));
  EXPECT_EQ(ivecs, (std::vector<std::vector<int>>{{7, 8, 9}}));
}

}  // namespace strata
