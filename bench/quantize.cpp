// bench/quantize: nearest-word search on real SIFT descriptors. ANN_SIFT10K (../shared/data/vision/descriptors/
// ann_sift10k: 10,000 base vectors as the words, 100 queries, exact ground truth): exact linear scan against GNNS
// over a grid of restarts R and expansions E on the exact k-NN graph of the words. Prints 1-NN accuracy, distance
// computations per query, the reduction against linear scan, and queries per second, all measured in this run.
// Part (b): a vocabulary trained by k-means on the SIFT of the real images in ../shared/data/vision (every fifth
// image held out), held-out descriptors labelled by exact search; GNNS over a grid, exact search as batched
// matrix products, and SGNNS on the dlib video sequence (each feature seeded with the word of its match in the
// previous frame).
// Part (e): a 100,000-word vocabulary trained by approximate k-means (GNNS assignment) on the SIFT of the real
// images in ../shared/data/vision and Debian's visp-images-data (apt-get install visp-images-data; without it,
// fewer descriptors), every fifth image held out: training time, loading time, and GNNS against linear scan.
//   quantize [--data DIR] [--k K] [--repeat N] [--part a|b|d|e|all] [--words N] [--iterations N] [--plots DIR]
//            [--big-words N] [--visp DIR] [--queries N]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "ann_peers.h"
#include "arguments.h"
#include "bench_data.h"
#include "plot.h"
#include "strata/core/errors.h"
#include "strata/place/batched_search.h"
#include "strata/place/image_features.h"
#include "strata/place/quantizer.h"
#include "strata/place/vocabulary.h"
#include "strata/place/vocabulary_io.h"

namespace {

using namespace strata;

struct Arguments {
  std::string data = bench::dataDirectory();
  int k = 20;
  int repeat = 3;
  std::string part = "all";
  int words = 10000;
  int iterations = 5;
  std::string plots = ".";
  int big_words = 100000;
  std::string visp = "/usr/share/visp-images-data/ViSP-images";
  int queries = 5000;
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  bench::ArgumentReader in(argc, argv, "bench/quantize.cpp");
  while (in.next()) {
    if (in.is("--data")) a.data = in.value();
    else if (in.is("--k")) a.k = in.integer();
    else if (in.is("--repeat")) a.repeat = in.integer();
    else if (in.is("--part")) a.part = in.value();
    else if (in.is("--words")) a.words = in.integer();
    else if (in.is("--iterations")) a.iterations = in.integer();
    else if (in.is("--plots")) a.plots = in.value();
    else if (in.is("--big-words")) a.big_words = in.integer();
    else if (in.is("--visp")) a.visp = in.value();
    else if (in.is("--queries")) a.queries = in.integer();
    else in.unknown();
  }
  return a;
}

struct Measured {
  double accuracy = 0, computations = 0, queries_per_second = 0;
};

// Best-of-repeat time over all queries; accuracy against the ground truth's first neighbour.
Measured measure(const Quantizer& q, const Descriptors& queries, const std::vector<std::vector<int>>& truth,
                 int repeat) {
  Measured m;
  double best = 1e300;
  for (int r = 0; r < repeat; ++r) {
    int correct = 0;
    long computations = 0;
    const auto start = std::chrono::steady_clock::now();
    for (Eigen::Index i = 0; i < queries.rows(); ++i) {
      const Quantized out = q.quantize(queries.row(i).data(), {-1, static_cast<std::uint64_t>(i)});
      correct += out.word == truth[i][0];
      computations += out.distance_computations;
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    m.accuracy = static_cast<double>(correct) / queries.rows();
    m.computations = static_cast<double>(computations) / queries.rows();
  }
  m.queries_per_second = queries.rows() / best;
  return m;
}

const char* kHeader = "%-30s %9s %12s %10s %12s\n";
const char* kRow = "%-30s %9.3f %12.1f %10.1f %12.0f\n";

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Part (a): ANN_SIFT10K.
void partA(const Arguments& args, const std::string& dir) {
  const Descriptors words = readFvecs(dir + "siftsmall_base.fvecs");
  const Descriptors queries = readFvecs(dir + "siftsmall_query.fvecs");
  const auto truth = readIvecs(dir + "siftsmall_groundtruth.ivecs");
  const auto start = std::chrono::steady_clock::now();
  const KnnGraph directed = buildKnnGraphExact(words, args.k);
  const KnnGraph graph = withReverseEdges(words, directed, 2 * args.k);
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "bench/quantize: ANN_SIFT10K, %ld words x %ld dims, %ld queries; exact %d-NN graph with reverse edges (degree <= "
      "%d) built in %.2f s\n",
      static_cast<long>(words.rows()), static_cast<long>(words.cols()), static_cast<long>(queries.rows()), args.k,
      2 * args.k, build);
  const LinearScanQuantizer linear(words);
  const Measured base = measure(linear, queries, truth, args.repeat);
  std::printf(kHeader, "method", "accuracy", "dist/query", "fewer x", "queries/s");
  std::printf(kRow, "linear scan", base.accuracy, base.computations, 1.0, base.queries_per_second);
  auto row = [&](const KnnGraph& g, const GnnsOptions& o, const char* label) {
    const GnnsQuantizer gnns(words, g, o);
    const Measured m = measure(gnns, queries, truth, args.repeat);
    char name[64];
    std::snprintf(name, sizeof name, "%s R=%d E=%d K=%d", label, o.restarts, o.expansions, o.pool);
    std::printf(kRow, name, m.accuracy, m.computations, base.computations / m.computations, m.queries_per_second);
  };
  // Plain GNNS (K = 1): restarts buy accuracy.
  for (int expansions : {10, 20}) {
    for (int restarts : {1, 4, 16, 64}) {
      if (expansions > args.k) continue;
      GnnsOptions o;
      o.restarts = restarts;
      o.expansions = expansions;
      o.steps = 100;
      row(directed, o, "GNNS");
    }
  }
  // The same pipeline from an approximate (NN-descent) graph, for vocabularies too large for the exact build.
  const auto approximate_start = std::chrono::steady_clock::now();
  const KnnGraph approximate = buildKnnGraphApproximate(words, args.k);
  const double approximate_seconds = seconds(approximate_start);
  std::size_t recalled = 0;
  for (int i = 0; i < directed.nodes(); ++i) {
    for (int e = 0; e < approximate.degree(i); ++e) {
      recalled += std::count(directed.of(i), directed.of(i) + directed.degree(i), approximate.of(i)[e]);
    }
  }
  std::printf("NN-descent %d-NN graph in %.2f s (exact: %.2f s), recall %.3f of the exact neighbours\n", args.k,
              approximate_seconds, build, static_cast<double>(recalled) / directed.neighbours.size());
  const KnnGraph approximate_diverse = diversified(words, withReverseEdges(words, approximate, 2 * args.k), 2 * args.k);
  for (int restarts : {1, 2}) {
    GnnsOptions o;
    o.restarts = restarts;
    o.expansions = 2 * args.k;
    o.steps = 1000;
    o.pool = 32;
    row(approximate_diverse, o, "NN-descent+rev+div");
  }
  // GNNS keeping the K nearest words seen and stepping from the nearest unexpanded one, on the graph with
  // reverse edges, then on its diversified version.
  const KnnGraph diverse = diversified(words, graph, 2 * args.k);
  for (const KnnGraph* g : {&graph, &diverse}) {
    for (int pool : {8, 16, 32, 64}) {
      for (int restarts : {1, 2}) {
        GnnsOptions o;
        o.restarts = restarts;
        o.expansions = 2 * args.k;
        o.steps = 1000;
        o.pool = pool;
        row(*g, o, g == &graph ? "GNNS+rev" : "GNNS+rev+div");
      }
    }
  }
}

// Every image file under dir, in name order.
std::vector<std::string> imagesUnder(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".pgm" || ext == ".ppm"))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct SequenceResult {
  double accuracy = 0, computations = 0, seconds = 0;
  std::size_t features = 0, seeded = 0;
  double seeded_accuracy = 0, seeded_computations = 0;  // over the features that had a match
};

enum class Seeding { None, Matched, Nearest };

// Quantizes a video's frames in order. Seeding::Matched: a feature matched (ratio test) to one of the previous
// frame's starts from that feature's word (SGNNS), the others search as plain GNNS; Seeding::Nearest: the others
// start from the word of their nearest previous feature (a weak seed).
SequenceResult runSequence(const GnnsQuantizer& q, const std::vector<const ImageFeatures*>& frames,
                           const std::vector<std::vector<int>>& truth, const std::vector<std::vector<bool>>& matched,
                           Seeding seeding) {
  const bool sequential = seeding != Seeding::None;
  SequenceResult r;
  std::vector<int> previous_words;
  long correct = 0, computations = 0, seeded_correct = 0, seeded_computations = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Descriptors& d = frames[f]->descriptors;
    const RatioMatches previous = sequential && f > 0
                                      ? ratioMatches(d, frames[f - 1]->descriptors)
                                      : RatioMatches{std::vector<int>(d.rows(), -1), std::vector<int>(d.rows(), -1)};
    const std::vector<int>& match = previous.match;
    std::vector<int> words(d.rows());
    for (Eigen::Index i = 0; i < d.rows(); ++i) {
      QuantizeHint hint{-1, static_cast<std::uint64_t>(f * 100000 + i)};
      if (match[i] >= 0) {
        hint.start_word = previous_words[match[i]];
        ++r.seeded;
      } else if (seeding == Seeding::Nearest && previous.nearest[i] >= 0) {
        hint.start_word = previous_words[previous.nearest[i]];
        hint.weak = true;
      }
      const Quantized out = q.quantize(d.row(i).data(), hint);
      words[i] = out.word;
      correct += out.word == truth[f][i];
      computations += out.distance_computations;
      ++r.features;
      if (f > 0 && (sequential ? match[i] >= 0 : matched[f][i])) {
        seeded_correct += out.word == truth[f][i];
        seeded_computations += out.distance_computations;
      }
    }
    previous_words = std::move(words);
  }
  r.seconds = seconds(start);
  r.accuracy = static_cast<double>(correct) / r.features;
  r.computations = static_cast<double>(computations) / r.features;
  std::size_t with_match = 0;
  for (std::size_t f = 1; f < matched.size(); ++f) with_match += std::count(matched[f].begin(), matched[f].end(), true);
  r.seeded_accuracy = static_cast<double>(seeded_correct) / std::max<std::size_t>(1, with_match);
  r.seeded_computations = static_cast<double>(seeded_computations) / std::max<std::size_t>(1, with_match);
  return r;
}

// Part (c): SGNNS against GNNS on a real video (the features' previous-frame matching is timed with SGNNS).
void partC(const Arguments& args, const Vocabulary& vocabulary, const std::vector<ImageFeatures>& all,
           const std::vector<std::string>& images) {
  std::vector<const ImageFeatures*> frames;
  std::vector<std::vector<int>> truth;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].find("sequences/dlib_video_frames") == std::string::npos) continue;
    frames.push_back(&all[i]);
    truth.push_back(nearestWordsBatched(all[i].descriptors, vocabulary.words).word);
  }
  std::vector<std::vector<bool>> matched(frames.size());
  for (std::size_t f = 1; f < frames.size(); ++f) {
    for (int m : matchByRatio(frames[f]->descriptors, frames[f - 1]->descriptors)) matched[f].push_back(m >= 0);
  }
  std::printf(
      "\nbench/quantize (c): the dlib video, %zu frames in order (a fifth of them held out of the training);\n"
      "features matched to the previous frame (ratio 0.8) start SGNNS from that feature's word\n",
      frames.size());
  std::printf("%-30s %9s %12s %12s %9s %14s %14s\n", "method", "accuracy", "dist/query", "features/s", "matched",
              "matched: acc", "matched: dist");
  // hnswlib on the same frames, one feature at a time (it has no use for the previous frame).
  double hnsw99 = 0, sgnns99 = 0;  // the fastest at >= 99% accuracy, features per second
  for (int ef : {10, 20, 40, 80}) {
    const auto peer = bench::hnsw(vocabulary.words, ef);
    long correct = 0, computations = 0, count = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t f = 0; f < frames.size(); ++f) {
      for (Eigen::Index i = 0; i < frames[f]->descriptors.rows(); ++i) {
        const Quantized out = peer->quantize(frames[f]->descriptors.row(i).data());
        correct += out.word == truth[f][i];
        computations += out.distance_computations;
        ++count;
      }
    }
    char name[64];
    std::snprintf(name, sizeof name, "hnswlib HNSW ef=%d", ef);
    const double accuracy = static_cast<double>(correct) / count, per_second = count / seconds(start);
    std::printf("%-30s %9.3f %12.1f %12.0f\n", name, accuracy, static_cast<double>(computations) / count, per_second);
    if (accuracy >= 0.99) hnsw99 = std::max(hnsw99, per_second);
  }
  // GNNS's accuracy against distance computations, to compare the seeded runs with at the same accuracy.
  std::vector<std::pair<double, double>> gnns_curve;  // (accuracy, computations)
  auto row = [&](const std::string& name, const SequenceResult& r) {
    std::printf("%-30s %9.3f %12.1f %12.0f %8.0f%% %14.3f %14.1f\n", name.c_str(), r.accuracy, r.computations,
                r.features / r.seconds, 100.0 * r.seeded / r.features, r.seeded_accuracy, r.seeded_computations);
  };
  GnnsOptions g;
  g.restarts = 1;
  g.seeded_restarts = 1;
  g.expansions = 2 * args.k;
  g.steps = 1000;
  for (int pool : {1, 2, 4, 8, 12, 16, 24, 32, 48, 64}) {
    g.pool = pool;
    const SequenceResult r =
        runSequence(GnnsQuantizer(vocabulary.words, vocabulary.graph, g), frames, truth, matched, Seeding::None);
    gnns_curve.emplace_back(r.accuracy, r.computations);
    row("GNNS R=1 K=" + std::to_string(pool), r);
  }
  std::sort(gnns_curve.begin(), gnns_curve.end());
  // GNNS's computations at an accuracy, linearly between the measured points (none beyond the best one).
  auto gnnsAt = [&](double accuracy) {
    for (std::size_t i = 1; i < gnns_curve.size(); ++i) {
      const auto& [a0, c0] = gnns_curve[i - 1];
      const auto& [a1, c1] = gnns_curve[i];
      if (accuracy <= a1) return accuracy <= a0 ? c0 : c0 + (c1 - c0) * (accuracy - a0) / (a1 - a0);
    }
    return -1.0;
  };
  double best_ratio = 0;
  std::string best_name;
  for (const Seeding seeding : {Seeding::Matched, Seeding::Nearest}) {
    for (int pool : {8, 16, 32}) {
      for (int seeded_pool : {1, 2, 4}) {
        for (int weak_pool : seeding == Seeding::Nearest ? std::vector<int>{4, 8, 16, 24} : std::vector<int>{0}) {
          g.pool = pool;
          g.seeded_pool = seeded_pool;
          g.weak_seed_pool = weak_pool;
          const SequenceResult r =
              runSequence(GnnsQuantizer(vocabulary.words, vocabulary.graph, g), frames, truth, matched, seeding);
          std::string name = "SGNNS K=" + std::to_string(pool) + " seeded K=" + std::to_string(seeded_pool);
          if (seeding == Seeding::Nearest) name += " weak K=" + std::to_string(weak_pool);
          row(name, r);
          const double gnns = gnnsAt(r.accuracy);
          if (r.accuracy >= 0.99) sgnns99 = std::max(sgnns99, r.features / r.seconds);
          if (r.accuracy >= 0.99 && gnns > 0 && gnns / r.computations > best_ratio) {
            best_ratio = gnns / r.computations;
            best_name = name;
          }
        }
      }
    }
  }
  if (best_ratio > 0) {
    std::printf(
        "SGNNS at >= 99%% accuracy: %.2fx fewer distance computations per feature than GNNS at the same accuracy "
        "(%s; GNNS interpolated between its measured pools)\n",
        best_ratio, best_name.c_str());
  }
  if (hnsw99 > 0 && sgnns99 > 0) {
    std::printf(
        "at >= 99%% accuracy SGNNS (with its previous-frame matching) is %.2fx as fast as hnswlib (%.0f against %.0f "
        "features/s)\n",
        sgnns99 / hnsw99, sgnns99, hnsw99);
  }
}

// SIFT of each image (1,500 at most); the descriptors of every fifth image held out of the training set.
struct HeldOutSplit {
  std::vector<ImageFeatures> features;  // per image
  Descriptors train, held_out;
};

HeldOutSplit siftWithHeldOut(const std::vector<std::string>& images) {
  HeldOutSplit split;
  split.features.reserve(images.size());
  for (const std::string& image : images) split.features.push_back(extractSift(image, 1500));
  std::vector<const Descriptors*> training, held_out;
  for (std::size_t i = 0; i < split.features.size(); ++i) {
    (i % 5 == 4 ? held_out : training).push_back(&split.features[i].descriptors);
  }
  split.train = stackRows(training);
  split.held_out = stackRows(held_out);
  return split;
}

// Part (b): a vocabulary of real SIFT.
void partB(const Arguments& args) {
  const std::vector<std::string> images = imagesUnder(args.data + "/vision");
  auto start = std::chrono::steady_clock::now();
  const HeldOutSplit split = siftWithHeldOut(images);
  const std::vector<ImageFeatures>& features = split.features;
  const Descriptors& train = split.train;
  const Descriptors& queries = split.held_out;
  std::printf("\nbench/quantize (b): SIFT of %zu real images in %.1f s: %ld training and %ld held-out descriptors\n",
              images.size(), seconds(start), static_cast<long>(train.rows()), static_cast<long>(queries.rows()));
  KMeansOptions o;
  o.words = args.words;
  o.iterations = args.iterations;
  o.graph_k = args.k;
  const bool tty = ::isatty(STDERR_FILENO);
  o.progress = [&](int it, int total, std::size_t changed) {
    if (tty) std::fprintf(stderr, "\r  k-means iteration %d/%d, %zu assignments changed   ", it, total, changed);
  };
  start = std::chrono::steady_clock::now();
  const Vocabulary vocabulary = trainVocabulary(train, o);
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  std::printf("vocabulary: %ld words, %d Lloyd iterations and the word graph in %.1f s\n",
              static_cast<long>(vocabulary.words.rows()), args.iterations, seconds(start));
  start = std::chrono::steady_clock::now();
  const BatchedNearest exact = nearestWordsBatched(queries, vocabulary.words);
  const double batched_seconds = seconds(start);
  std::vector<std::vector<int>> truth;
  for (int w : exact.word) truth.push_back({w});
  const LinearScanQuantizer linear(vocabulary.words);
  const Measured base = measure(linear, queries, truth, 1);
  std::printf(kHeader, "method", "accuracy", "dist/query", "fewer x", "queries/s");
  std::printf(kRow, "linear scan", base.accuracy, base.computations, 1.0, base.queries_per_second);
  std::printf(kRow, "exact, batched GEMM", 1.0, base.computations, 1.0, queries.rows() / batched_seconds);
  // Every row also becomes a point of the two plots (accuracy against distance computations, and against speed).
  std::map<std::string, bench::Series> by_computations, by_speed;
  std::vector<std::string> order;
  auto report = [&](const std::string& series, const std::string& row, const Measured& m) {
    std::printf(kRow, row.c_str(), m.accuracy, m.computations, base.computations / m.computations,
                m.queries_per_second);
    if (!by_computations.count(series)) order.push_back(series);
    by_computations[series].name = by_speed[series].name = series;
    by_computations[series].points.emplace_back(m.computations, m.accuracy);
    by_speed[series].points.emplace_back(m.queries_per_second, m.accuracy);
  };
  by_speed["exact, batched GEMM"] = {"exact, batched GEMM", {{queries.rows() / batched_seconds, 1.0}}};
  for (int restarts : {1, 2}) {
    for (int pool : {4, 8, 16, 32}) {
      GnnsOptions g;
      g.restarts = restarts;
      g.expansions = 2 * args.k;
      g.steps = 1000;
      g.pool = pool;
      const GnnsQuantizer gnns(vocabulary.words, vocabulary.graph, g);
      report("GNNS R=" + std::to_string(restarts), "GNNS R=" + std::to_string(restarts) + " K=" + std::to_string(pool),
             measure(gnns, queries, truth, args.repeat));
    }
  }
  // The peers, on the same words and queries (FLANN counts checks, a lower bound of its distance computations).
  for (int checks : {32, 64, 128, 256, 512, 1024, 2048}) {
    report("FLANN k-means tree", "FLANN k-means tree c=" + std::to_string(checks),
           measure(*bench::flannKMeansTree(vocabulary.words, checks), queries, truth, args.repeat));
  }
  for (int checks : {64, 256, 1024, 4096}) {
    report("FLANN 4 kd-trees", "FLANN 4 kd-trees c=" + std::to_string(checks),
           measure(*bench::flannKdTrees(vocabulary.words, checks), queries, truth, args.repeat));
  }
  for (int ef : {10, 20, 40, 80, 160}) {
    report("hnswlib HNSW", "hnswlib HNSW ef=" + std::to_string(ef),
           measure(*bench::hnsw(vocabulary.words, ef), queries, truth, args.repeat));
  }
  // Wall time at 99% accuracy: each method's fastest setting that reaches it, against GNNS's.
  auto fastestAt99 = [&](const std::string& series) {
    double best = 0;
    for (const auto& [qps, accuracy] : by_speed[series].points) {
      if (accuracy >= 0.99) best = std::max(best, qps);
    }
    return best;
  };
  const double gnns99 = std::max(fastestAt99("GNNS R=1"), fastestAt99("GNNS R=2"));
  for (const std::string peer : {"exact, batched GEMM", "FLANN k-means tree", "FLANN 4 kd-trees", "hnswlib HNSW"}) {
    const double q = fastestAt99(peer);
    if (q > 0 && gnns99 > 0)
      std::printf("at >= 99%% accuracy GNNS is %.2fx as fast as %s (%.0f against %.0f queries/s)\n", gnns99 / q,
                  peer.c_str(), gnns99, q);
  }
  std::vector<bench::Series> computations, speed{by_speed["exact, batched GEMM"]};
  for (const std::string& name : order) {
    computations.push_back(by_computations[name]);
    speed.push_back(by_speed[name]);
  }
  const std::string title = std::to_string(vocabulary.words.rows()) + " words of real SIFT, held-out descriptors";
  bench::writeLogXPlot(args.plots + "/quantize_accuracy_vs_distances.png", title, "distance computations per query",
                       "1-NN accuracy", computations, 0.7, 1.0);
  bench::writeLogXPlot(args.plots + "/quantize_accuracy_vs_speed.png", title, "queries per second (one thread)",
                       "1-NN accuracy", speed, 0.7, 1.0);
  std::printf("plots: %s/quantize_accuracy_vs_distances.png, %s/quantize_accuracy_vs_speed.png\n", args.plots.c_str(),
              args.plots.c_str());
  partC(args, vocabulary, features, images);
}

// Best-of-five time to load a vocabulary file.
double loadSeconds(const std::string& path, Eigen::Index words) {
  double best = 1e300;
  for (int r = 0; r < 5; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const Vocabulary loaded = loadVocabulary(path);
    best = std::min(best, seconds(start));
    if (loaded.words.rows() != words) throw InvalidArgument("load gave the wrong size");
  }
  return best;
}

// Part (d): how long loading a 100,000-word vocabulary takes (words of 128 floats, a graph of degree 40; the values
// do not matter for the time, so they are random).
void partD() {
  Vocabulary v;
  const int words = 100000, degree = 40;
  v.words = Descriptors::Random(words, 128);
  v.idf.assign(words, 1.0f);
  v.graph.k = degree;
  v.graph.offsets.assign(1, 0);
  std::uint64_t x = 1;
  for (int i = 0; i < words; ++i) {
    for (int e = 0; e < degree; ++e) {
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;
      v.graph.neighbours.push_back(static_cast<int>((x >> 33) % words));
    }
    v.graph.offsets.push_back(static_cast<int>(v.graph.neighbours.size()));
  }
  const std::string path = (std::filesystem::temp_directory_path() / "strata_bench_vocabulary_100k.bin").string();
  saveVocabulary(v, path);
  const double best = loadSeconds(path, words);
  std::printf(
      "\nbench/quantize (d): loading a 100,000-word vocabulary (%.0f MB, graph degree %d): %.1f ms (best of 5)\n",
      std::filesystem::file_size(path) / 1e6, degree, 1e3 * best);
  std::filesystem::remove(path);
}

// Part (e): a large vocabulary by approximate k-means.
void partE(const Arguments& args) {
  std::vector<std::string> images = imagesUnder(args.data + "/vision");
  const bool visp = !args.visp.empty() && std::filesystem::is_directory(args.visp);
  if (visp) {
    for (const std::string& image : imagesUnder(args.visp)) images.push_back(image);
  }
  auto start = std::chrono::steady_clock::now();
  const HeldOutSplit split = siftWithHeldOut(images);
  const Descriptors& train = split.train;
  const Descriptors& all_queries = split.held_out;
  std::printf(
      "\nbench/quantize (e): SIFT of %zu real images (%s) in %.1f s: %ld training, %ld held-out descriptors\n",
      images.size(),
      visp ? "../shared/data/vision and visp-images-data" : "../shared/data/vision only: visp-images-data not found",
      seconds(start), static_cast<long>(train.rows()), static_cast<long>(all_queries.rows()));
  KMeansOptions o;
  o.words = args.big_words;
  o.iterations = args.iterations;
  o.graph_k = args.k;
  o.graph_assignment_from = std::min(o.graph_assignment_from, args.big_words);
  const bool tty = ::isatty(STDERR_FILENO);
  start = std::chrono::steady_clock::now();
  o.progress = [&](int it, int total, std::size_t changed) {
    if (tty)
      std::fprintf(stderr, "\r  approximate k-means iteration %d/%d, %zu assignments changed, %.0f s   ", it, total,
                   changed, seconds(start));
  };
  const Vocabulary vocabulary = trainVocabulary(train, o);
  if (tty) std::fprintf(stderr, "\r%78s\r", "");
  std::printf(
      "vocabulary: %ld words by approximate k-means (%d iterations, GNNS assignment) and the word graph in %.1f s\n",
      static_cast<long>(vocabulary.words.rows()), args.iterations, seconds(start));
  const std::string path = (std::filesystem::temp_directory_path() / "strata_bench_vocabulary_big.bin").string();
  saveVocabulary(vocabulary, path);
  std::printf("loading it (%.0f MB): %.1f ms (best of 5)\n", std::filesystem::file_size(path) / 1e6,
              1e3 * loadSeconds(path, vocabulary.words.rows()));
  std::filesystem::remove(path);
  // An even subsample of the held-out descriptors, labelled by exact search.
  const Eigen::Index n = std::min<Eigen::Index>(args.queries, all_queries.rows());
  Descriptors queries(n, all_queries.cols());
  for (Eigen::Index i = 0; i < n; ++i) queries.row(i) = all_queries.row(i * all_queries.rows() / n);
  std::vector<std::vector<int>> truth;
  for (int w : nearestWordsBatched(queries, vocabulary.words).word) truth.push_back({w});
  const LinearScanQuantizer linear(vocabulary.words);
  const Measured base = measure(linear, queries.topRows(std::min<Eigen::Index>(n, 500)), truth, 1);
  std::printf("%ld held-out queries\n", static_cast<long>(n));
  std::printf(kHeader, "method", "accuracy", "dist/query", "fewer x", "queries/s");
  std::printf(kRow, "linear scan (500 queries)", base.accuracy, base.computations, 1.0, base.queries_per_second);
  double best_fewer = 0;
  for (int restarts : {1, 2}) {
    for (int pool : {32, 64, 128, 256}) {
      GnnsOptions g;
      g.restarts = restarts;
      g.expansions = 2 * args.k;
      g.steps = 1 << 20;
      g.pool = pool;
      const Measured m = measure(GnnsQuantizer(vocabulary.words, vocabulary.graph, g), queries, truth, args.repeat);
      std::printf(kRow, ("GNNS R=" + std::to_string(restarts) + " K=" + std::to_string(pool)).c_str(), m.accuracy,
                  m.computations, base.computations / m.computations, m.queries_per_second);
      if (m.accuracy >= 0.99) best_fewer = std::max(best_fewer, base.computations / m.computations);
    }
  }
  if (best_fewer > 0)
    std::printf("GNNS at >= 99%% accuracy: %.1fx fewer distance computations than linear scan\n", best_fewer);
  else std::printf("GNNS did not reach 99%% accuracy on this grid\n");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parseArguments(argc, argv);
    const std::string dir = args.data + "/vision/descriptors/ann_sift10k/";
    if (!std::ifstream(dir + "siftsmall_base.fvecs")) return bench::missingData("quantize", dir);
    if (args.part == "a" || args.part == "all") partA(args, dir);
    if (args.part == "b" || args.part == "all") partB(args);
    if (args.part == "d" || args.part == "all") partD();
    if (args.part == "e" || args.part == "all") partE(args);
    return 0;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "quantize: %s\n", e.what());
    return 1;
  }
}
