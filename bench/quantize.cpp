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
// Part (f): SGNNS on sparse keyframes (ten TUM RGB-D frames in order), as part (c). --part s runs (c) and (f) alone,
// --part w (b)'s table of the held-out words alone.
//   quantize [--data DIR] [--k K] [--repeat N] [--part a|b|s|w|d|e|all] [--words N] [--iterations N] [--plots DIR]
//            [--big-words N] [--visp DIR] [--queries N] [--vocabulary FILE] [--quick]
// --vocabulary caches part (b)'s vocabulary between runs (trained and saved when FILE is missing).
#include <unistd.h>

#include <algorithm>
#include <array>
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
#include "strata/place/distance_kernel.h"
#include "strata/place/image_features.h"
#include "strata/place/image_folder.h"
#include "strata/place/keypoint_neighbours.h"
#include "strata/place/quantizer.h"
#include "strata/place/vocabulary.h"
#include "strata/place/vocabulary_io.h"

namespace {

using namespace strata;

// --quick: every grid below cut to its first and last values (CI's smoke run exercises the code, not the figures).
bool quick_grids = false;
std::vector<int> grid(std::vector<int> values) {
  if (quick_grids && values.size() > 2) values = {values.front(), values.back()};
  return values;
}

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
  std::string vocabulary;  // part (b): load the vocabulary from here when the file exists, else train and save it
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  bench::ArgumentReader in(argc, argv, "bench/quantize.cpp");
  while (in.next()) {
    if (in.is("--data")) a.data = in.value();
    else if (in.is("--k")) a.k = in.integer();
    else if (in.is("--repeat")) a.repeat = in.integer();
    else if (in.is("--part")) {
      a.part = in.value();
      if (a.part != "a" && a.part != "b" && a.part != "s" && a.part != "w" && a.part != "d" && a.part != "e" &&
          a.part != "all")
        throw InvalidArgument("--part " + a.part + ": one of a, b, s, w, d, e, all");
    }
    else if (in.is("--words")) a.words = in.integer();
    else if (in.is("--iterations")) a.iterations = in.integer();
    else if (in.is("--plots")) a.plots = in.value();
    else if (in.is("--big-words")) a.big_words = in.integer();
    else if (in.is("--visp")) a.visp = in.value();
    else if (in.is("--queries")) a.queries = in.integer();
    else if (in.is("--vocabulary")) a.vocabulary = in.value();
    else if (in.is("--quick")) quick_grids = true;
    else in.unknown();
  }
  return a;
}

struct Measured {
  double accuracy = 0, computations = 0, queries_per_second = 0;
};

// Best-of-repeat time over all queries; accuracy against the ground truth's first neighbour. A peer's distances
// are counted in a pass of their own after the timed ones (AnnPeer::distances), never inside them.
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
  if (const auto* peer = dynamic_cast<const bench::AnnPeer*>(&q)) {
    long computations = 0;
    for (Eigen::Index i = 0; i < queries.rows(); ++i) computations += peer->distances(queries.row(i).data());
    m.computations = static_cast<double>(computations) / queries.rows();
  }
  return m;
}

const char* kHeader = "%-36s %9s %12s %10s %12s\n";
const char* kRow = "%-36s %9.3f %12.1f %10.1f %12.0f\n";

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
  double matching_seconds = 0;  // of `seconds`: the ratio-test matching to the previous frame (SGNNS's hints)
  std::size_t features = 0, seeded = 0;
  double seeded_accuracy = 0, seeded_computations = 0;  // over the features that had a match
};

enum class Seeding { None, Matched, Nearest, Pixel, Window };
// Seeding::Window's radius [px]: room for a video's frame-to-frame motion at 640 x 480 (the table's "matched"
// column says how many features it seeds).
constexpr double kWindowRadius = 32;

// Quantizes a video's frames in order. Seeding::Matched: a feature matched (ratio test) to one of the previous
// frame's starts from that feature's word (SGNNS), the others search as plain GNNS; Seeding::Nearest: the others
// start from the word of their nearest previous feature (a weak seed); Seeding::Pixel: every feature starts from
// the word of the previous frame's keypoint nearest in the image (a weak seed, no descriptor matching at all);
// Seeding::Window: as Nearest, with the ratio test among the previous features within kWindowRadius pixels only
// (ratioMatchesWithin) instead of the whole frame's.
SequenceResult runSequenceOnce(const GnnsQuantizer& q, const std::vector<const ImageFeatures*>& frames,
                               const std::vector<std::vector<int>>& truth,
                               const std::vector<std::vector<bool>>& matched, Seeding seeding) {
  const bool sequential = seeding != Seeding::None;
  SequenceResult r;
  std::vector<int> previous_words;
  long correct = 0, computations = 0, seeded_correct = 0, seeded_computations = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Descriptors& d = frames[f]->descriptors;
    const auto matching_start = std::chrono::steady_clock::now();
    const bool by_descriptor = sequential && seeding != Seeding::Pixel && f > 0;
    const RatioMatches previous =
        !by_descriptor               ? RatioMatches{std::vector<int>(d.rows(), -1), std::vector<int>(d.rows(), -1)}
        : seeding == Seeding::Window ? ratioMatchesWithin(*frames[f], *frames[f - 1], kWindowRadius)
                                     : ratioMatches(d, frames[f - 1]->descriptors);
    const std::vector<int> nearest_pixel = seeding == Seeding::Pixel && f > 0
                                               ? nearestKeypoints(frames[f]->keypoints, frames[f - 1]->keypoints)
                                               : std::vector<int>(d.rows(), -1);
    r.matching_seconds += seconds(matching_start);
    const std::vector<int>& match = previous.match;
    std::vector<int> words(d.rows());
    for (Eigen::Index i = 0; i < d.rows(); ++i) {
      QuantizeHint hint{-1, static_cast<std::uint64_t>(f * 100000 + i)};
      if (match[i] >= 0) {
        hint.start_word = previous_words[match[i]];
        ++r.seeded;
      } else if ((seeding == Seeding::Nearest || seeding == Seeding::Window) && previous.nearest[i] >= 0) {
        hint.start_word = previous_words[previous.nearest[i]];
        hint.weak = true;
      } else if (nearest_pixel[i] >= 0) {
        hint.start_word = previous_words[nearest_pixel[i]];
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

// hnswlib over M and ef with its own kernel (and, with strata_kernel, with Strata's), one row per setting.
struct PeerRow {
  std::string series, name;
  Measured measured;
};
std::vector<PeerRow> hnswGrid(const Descriptors& words, const Descriptors& queries,
                              const std::vector<std::vector<int>>& truth, int repeat, bool strata_kernel) {
  std::vector<PeerRow> rows;
  const std::string series = strata_kernel ? "hnswlib, Strata's kernel" : "hnswlib HNSW";
  for (int M : grid({8, 12, 16, 24, 32})) {
    const bench::HnswIndex index(words, M, 200, strata_kernel);
    for (int ef : grid({8, 10, 12, 16, 20, 24, 32, 48, 64, 96})) {
      rows.push_back({series, series + " M=" + std::to_string(M) + " ef=" + std::to_string(ef),
                      measure(*index.search(ef), queries, truth, repeat)});
    }
  }
  return rows;
}

// Points (accuracy, value) sorted by accuracy: the value at an accuracy, linearly between measured points (-1
// beyond the most accurate one).
double interpolate(std::vector<std::pair<double, double>> curve, double accuracy) {
  std::sort(curve.begin(), curve.end());
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const auto& [a1, v1] = curve[i];
    if (accuracy > a1) continue;
    if (i == 0 || accuracy == a1) return v1;
    const auto& [a0, v0] = curve[i - 1];
    return v0 + (v1 - v0) * (accuracy - a0) / (a1 - a0);
  }
  return -1;
}

// The upper-left frontier of (accuracy, speed): for each point, the fastest speed at that accuracy or higher.
std::vector<std::pair<double, double>> frontier(std::vector<std::pair<double, double>> points) {
  std::sort(points.begin(), points.end());
  double best = 0;
  for (auto it = points.rbegin(); it != points.rend(); ++it) best = it->second = std::max(it->second, best);
  return points;
}

// The table's name of an SGNNS setting: the pools the seeding uses.
std::string sgnnsName(Seeding seeding, int entries, int pool, int seeded_pool, int weak_pool) {
  std::string name = seeding == Seeding::Pixel ? "SGNNS pixel" : seeding == Seeding::Window ? "SGNNS window" : "SGNNS";
  name += " P=" + std::to_string(entries) + " K=" + std::to_string(pool);
  if (seeding != Seeding::Pixel) name += " seeded K=" + std::to_string(seeded_pool);
  if (seeding != Seeding::Matched) name += " weak K=" + std::to_string(weak_pool);
  return name;
}

// SGNNS settings (entry words P, pool K, seeded K, weak K): weak starts with Seeding::Nearest, Window and Pixel
// (whose starts are all weak), none with Matched.
std::vector<std::array<int, 4>> sgnnsGrid(Seeding seeding) {
  std::vector<std::array<int, 4>> settings;
  for (int entries : {0, 32}) {
    // With matched seeds only, the unmatched features search as GNNS does: the pools GNNS's fastest settings near
    // 99% use, so that SGNNS's frontier holds GNNS's plus the matches' savings (on sparse keyframes few match).
    for (int pool : seeding == Seeding::Matched ? grid({12, 16, 20, 24, 28, 32}) : std::vector<int>{16, 32}) {
      if (seeding == Seeding::Pixel) {
        for (int weak_pool : grid({2, 4, 8, 16, 32})) settings.push_back({entries, pool, 0, weak_pool});
        continue;
      }
      if (seeding == Seeding::Window) {
        // Weak pools as dense as GNNS's near 99%: most of a video's features that match nothing start weak.
        for (int seeded_pool : {2, 4}) {
          for (int weak_pool : grid({8, 10, 12, 16, 24, 32})) settings.push_back({entries, pool, seeded_pool, weak_pool});
        }
        continue;
      }
      for (int seeded_pool : grid({1, 2, 4, 8})) {
        if (seeding == Seeding::Matched) settings.push_back({entries, pool, seeded_pool, 0});
        else if (seeded_pool > 1) {
          for (int weak_pool : grid({8, 16, 32})) settings.push_back({entries, pool, seeded_pool, weak_pool});
        }
      }
    }
  }
  return settings;
}

// Part (c) and (f): SGNNS against GNNS and hnswlib on a real sequence of frames in order; SGNNS timed with its
// hints given and with the previous-frame matching that makes them.
void sequenceComparison(const Arguments& args, const Vocabulary& vocabulary,
                        const std::vector<const ImageFeatures*>& frames, int repeat) {
  std::vector<std::vector<int>> truth;
  std::vector<const Descriptors*> parts;
  for (const ImageFeatures* f : frames) {
    truth.push_back(nearestWordsBatched(f->descriptors, vocabulary.words).word);
    parts.push_back(&f->descriptors);
  }
  std::vector<std::vector<bool>> matched(frames.size());
  for (std::size_t f = 1; f < frames.size(); ++f) {
    for (int m : matchByRatio(frames[f]->descriptors, frames[f - 1]->descriptors)) matched[f].push_back(m >= 0);
  }
  // hnswlib on the same features, one at a time (it has no use for the previous frame).
  const Descriptors all = stackRows(parts);
  std::vector<std::vector<int>> all_truth;
  for (const auto& t : truth) {
    for (int w : t) all_truth.push_back({w});
  }
  std::printf("%-36s %9s %12s %12s %12s %9s %14s %14s\n", "method", "accuracy", "dist/query", "features/s",
              "w/ matching", "matched", "matched: acc", "matched: dist");
  std::vector<std::pair<double, double>> hnsw_speed, gnns_speed, gnns_distances;  // (accuracy, value)
  std::string hnsw_best_name;
  double hnsw_best_speed = 0;
  for (const PeerRow& r : hnswGrid(vocabulary.words, all, all_truth, repeat, false)) {
    std::printf("%-36s %9.3f %12.1f %12.0f\n", r.name.c_str(), r.measured.accuracy, r.measured.computations,
                r.measured.queries_per_second);
    hnsw_speed.emplace_back(r.measured.accuracy, r.measured.queries_per_second);
    if (r.measured.accuracy >= 0.99 && r.measured.queries_per_second > hnsw_best_speed) {
      hnsw_best_speed = r.measured.queries_per_second;
      hnsw_best_name = r.name;
    }
  }
  auto row = [&](const std::string& name, const SequenceResult& r) {
    std::printf("%-36s %9.3f %12.1f %12.0f %12.0f %8.0f%% %14.3f %14.1f\n", name.c_str(), r.accuracy, r.computations,
                r.features / (r.seconds - r.matching_seconds), r.features / r.seconds, 100.0 * r.seeded / r.features,
                r.seeded_accuracy, r.seeded_computations);
  };
  // Every setting, GNNS's and SGNNS's, is timed once per round, and each keeps its best of `repeat` rounds: the
  // machine's drift over the run (its clock, the other core's load) falls on all of them alike.
  struct Job {
    std::string name;
    GnnsOptions options;
    Seeding seeding = Seeding::None;
    SequenceResult best;
  };
  std::vector<Job> jobs;
  GnnsOptions g;
  g.restarts = 1;
  g.seeded_restarts = 1;
  g.expansions = 2 * args.k;
  g.steps = 1000;
  for (int entries : {0, 32}) {
    for (int pool : grid({1, 2, 4, 8, 12, 16, 20, 24, 28, 32, 40, 48, 64})) {
      g.pool = pool;
      g.entry_words = entries;
      jobs.push_back({"GNNS P=" + std::to_string(entries) + " K=" + std::to_string(pool), g, Seeding::None, {}});
    }
  }
  for (const Seeding seeding : {Seeding::Matched, Seeding::Nearest, Seeding::Pixel, Seeding::Window}) {
    for (const auto& [entries, pool, seeded_pool, weak_pool] : sgnnsGrid(seeding)) {
      g.pool = pool;
      g.seeded_pool = seeded_pool;
      g.weak_seed_pool = weak_pool;
      g.entry_words = entries;
      jobs.push_back({sgnnsName(seeding, entries, pool, seeded_pool, weak_pool), g, seeding, {}});
    }
  }
  for (int round = 0; round < repeat; ++round) {
    for (Job& job : jobs) {
      const SequenceResult r = runSequenceOnce(GnnsQuantizer(vocabulary.words, vocabulary.graph, job.options),
                                               frames, truth, matched, job.seeding);
      if (round == 0 || r.seconds < job.best.seconds) job.best = r;
    }
  }
  for (const Job& job : jobs) {
    if (job.seeding != Seeding::None) continue;
    const SequenceResult& r = job.best;
    gnns_speed.emplace_back(r.accuracy, r.features / r.seconds);
    gnns_distances.emplace_back(r.accuracy, r.computations);
    row(job.name, r);
  }
  // SGNNS's speed with its hints given (the tracker matches each frame to the one before anyway) and with the
  // matching counted in its time.
  std::vector<std::pair<double, double>> sgnns_speed, sgnns_with_matching, sgnns_distances;
  double best_distance_ratio = 0;
  std::string best_name, best_matching_name;
  double best_speed = 0, best_matching_speed = 0;
  for (const Job& job : jobs) {
    if (job.seeding == Seeding::None) continue;
    const SequenceResult& r = job.best;
    const std::string& name = job.name;
    row(name, r);
    const double speed = r.features / (r.seconds - r.matching_seconds);
    sgnns_speed.emplace_back(r.accuracy, speed);
    sgnns_with_matching.emplace_back(r.accuracy, r.features / r.seconds);
    sgnns_distances.emplace_back(r.accuracy, r.computations);
    if (r.accuracy < 0.99) continue;
    const double distances = interpolate(gnns_distances, r.accuracy);
    if (distances > 0) best_distance_ratio = std::max(best_distance_ratio, distances / r.computations);
    if (speed > best_speed) {
      best_speed = speed;
      best_name = name;
    }
    if (r.features / r.seconds > best_matching_speed) {
      best_matching_speed = r.features / r.seconds;
      best_matching_name = name;
    }
  }
  const auto gnns_frontier = frontier(gnns_speed), hnsw_frontier = frontier(hnsw_speed);
  const double hnsw99 = interpolate(hnsw_frontier, 0.99), gnns99 = interpolate(gnns_frontier, 0.99);
  const double sgnns99 = interpolate(frontier(sgnns_speed), 0.99);
  const double sgnns99_matching = interpolate(frontier(sgnns_with_matching), 0.99);
  if (best_speed == 0) {
    std::printf("SGNNS did not reach 99%% accuracy on this grid\n");
    return;
  }
  std::printf("fastest at >= 99%% (features/s, on each frontier at 0.99): SGNNS %.0f (%.0f with its matching), GNNS "
              "%.0f, hnswlib at its best %.0f\n",
              sgnns99, sgnns99_matching, gnns99, hnsw99);
  std::printf("fastest settings measured at >= 99%%: SGNNS %s %.0f/s; with its matching %s %.0f/s (%.2fx %s, %.0f/s)\n",
              best_name.c_str(), best_speed, best_matching_name.c_str(), best_matching_speed,
              best_matching_speed / hnsw_best_speed, hnsw_best_name.c_str(), hnsw_best_speed);
  std::printf("SGNNS at >= 99%%: %.2fx as fast as hnswlib (%.2fx with its matching), %.2fx as fast as GNNS (%.2fx); "
              "%.2fx fewer distances than GNNS at the same accuracy\n",
              sgnns99 / hnsw99, sgnns99_matching / hnsw99, sgnns99 / gnns99, sgnns99_matching / gnns99,
              best_distance_ratio);
  // SGNNS's fastest against GNNS's fastest at every accuracy from 99% to the most SGNNS reaches (GNNS's frontier
  // at an accuracy is its fastest setting at that accuracy or more; where GNNS reaches none, SGNNS wins).
  double worst = 1e300, worst_matching = 1e300, worst_at = 0;
  const auto sgnns_frontier = frontier(sgnns_speed), matching_frontier = frontier(sgnns_with_matching);
  for (const auto& [accuracy, speed] : sgnns_frontier) {
    if (accuracy < 0.99) continue;
    double gnns = 0;
    for (const auto& [a, v] : gnns_frontier) {
      if (a >= accuracy) gnns = std::max(gnns, v);
    }
    double with_matching = 0;
    for (const auto& [a, v] : matching_frontier) {
      if (a >= accuracy) with_matching = std::max(with_matching, v);
    }
    if (gnns > 0 && speed / gnns < worst) {
      worst = speed / gnns;
      worst_at = accuracy;
    }
    if (gnns > 0) worst_matching = std::min(worst_matching, with_matching / gnns);
  }
  if (worst < 1e300)
    std::printf("SGNNS's fastest against GNNS's fastest at the same accuracy, from 99%% up: at worst %.2fx (at %.4f; "
                "%.2fx with its matching)\n",
                worst, worst_at, worst_matching);
  // The same on distances (no timing noise): GNNS's fewest at that accuracy or more over SGNNS's fewest.
  double fewest_ratio = 1e300, fewest_at = 0;
  for (const auto& [accuracy, distances] : sgnns_distances) {
    if (accuracy < 0.99) continue;
    double sgnns = distances, gnns = 1e300;
    for (const auto& [a, v] : sgnns_distances) {
      if (a >= accuracy) sgnns = std::min(sgnns, v);
    }
    for (const auto& [a, v] : gnns_distances) {
      if (a >= accuracy) gnns = std::min(gnns, v);
    }
    if (gnns < 1e300 && gnns / sgnns < fewest_ratio) {
      fewest_ratio = gnns / sgnns;
      fewest_at = accuracy;
    }
  }
  if (fewest_ratio < 1e300)
    std::printf("GNNS's fewest distances over SGNNS's at the same accuracy, from 99%% up: at worst %.2fx (at %.4f)\n",
                fewest_ratio, fewest_at);
}

// The fraction of a sequence's features with a ratio-test match in the frame before.
double matchedFraction(const std::vector<const ImageFeatures*>& frames) {
  std::size_t matched = 0, features = 0;
  for (std::size_t f = 1; f < frames.size(); ++f) {
    for (int m : matchByRatio(frames[f]->descriptors, frames[f - 1]->descriptors)) matched += m >= 0;
    features += frames[f]->descriptors.rows();
  }
  return static_cast<double>(matched) / std::max<std::size_t>(1, features);
}

// Part (c): the dlib video, every frame. Part (f): sparse keyframes, the ten TUM RGB-D freiburg2-desk frames of
// ../shared/data/vision/loop_closure/slambook_tum_fr2_desk in order, a keyframe sequence of a real SLAM dataset
// (far fewer of their features match the frame before than a video's).
void partsCF(const Arguments& args, const Vocabulary& vocabulary, const std::vector<ImageFeatures>& all,
             const std::vector<std::string>& images) {
  std::vector<const ImageFeatures*> video;
  std::vector<std::pair<std::string, const ImageFeatures*>> desk;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].find("sequences/dlib_video_frames") != std::string::npos) video.push_back(&all[i]);
    if (images[i].find("slambook_tum_fr2_desk") != std::string::npos) desk.emplace_back(images[i], &all[i]);
  }
  std::printf(
      "\nbench/quantize (c): the dlib video, %zu frames in order (a fifth of them held out of the training);\n"
      "features matched to the previous frame (ratio 0.8) start SGNNS from that feature's word; %.0f%% match\n",
      video.size(), 100 * matchedFraction(video));
  sequenceComparison(args, vocabulary, video, args.repeat);
  std::sort(desk.begin(), desk.end(), [](const auto& a, const auto& b) { return naturalLess(a.first, b.first); });
  std::vector<const ImageFeatures*> keyframes;
  for (const auto& [path, features] : desk) keyframes.push_back(features);
  std::printf("\nbench/quantize (f): sparse keyframes, the %zu TUM freiburg2-desk frames in order: %.0f%% of the "
              "features match the keyframe before\n",
              keyframes.size(), 100 * matchedFraction(keyframes));
  // Each setting timed over about as many features as on the video (the best of more runs of a shorter sequence),
  // so that the two sequences' timing noise is alike; once with --quick (the smoke run times nothing it reports).
  const auto features = [](const std::vector<const ImageFeatures*>& frames) {
    std::size_t n = 0;
    for (const ImageFeatures* f : frames) n += static_cast<std::size_t>(f->descriptors.rows());
    return n;
  };
  const std::size_t per_run = std::max<std::size_t>(1, features(keyframes));
  const auto scale = static_cast<int>((features(video) + per_run - 1) / per_run);
  sequenceComparison(args, vocabulary, keyframes, quick_grids ? args.repeat : args.repeat * std::max(1, scale));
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

// Part (b)'s table: every method on the held-out descriptors, with the plots.
void wordsTable(const Arguments& args, const Vocabulary& vocabulary, const Descriptors& queries) {
  auto start = std::chrono::steady_clock::now();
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
  // GNNS from a random word, and from the nearest of P entry words.
  for (int entries : grid({0, 16, 32, 64})) {
    for (int pool : grid({4, 8, 12, 16, 20, 24, 28, 32, 40, 48})) {
      if (entries > 0 && pool < 12) continue;
      GnnsOptions g;
      g.restarts = 1;
      g.expansions = 2 * args.k;
      g.steps = 1000;
      g.pool = pool;
      g.entry_words = entries;
      const GnnsQuantizer gnns(vocabulary.words, vocabulary.graph, g);
      report(entries > 0 ? "GNNS, entry words" : "GNNS",
             "GNNS P=" + std::to_string(entries) + " K=" + std::to_string(pool),
             measure(gnns, queries, truth, args.repeat));
    }
  }
  // The peers, on the same words and queries, each over its own parameters (FLANN counts checks, a lower bound of
  // its distance computations).
  for (int branching : grid({16, 32, 64})) {
    for (int checks : grid({32, 64, 128, 256, 512, 1024, 2048})) {
      report("FLANN k-means tree", "FLANN k-means b=" + std::to_string(branching) + " c=" + std::to_string(checks),
             measure(*bench::flannKMeansTree(vocabulary.words, checks, branching), queries, truth, args.repeat));
    }
  }
  for (int trees : grid({1, 4, 8, 16})) {
    for (int checks : grid({64, 256, 1024, 4096})) {
      report("FLANN kd-trees", "FLANN " + std::to_string(trees) + " kd-trees c=" + std::to_string(checks),
             measure(*bench::flannKdTrees(vocabulary.words, checks, trees), queries, truth, args.repeat));
    }
  }
  for (const bool strata_kernel : {false, true}) {
    for (const PeerRow& r : hnswGrid(vocabulary.words, queries, truth, args.repeat, strata_kernel))
      report(r.series, r.name, r.measured);
  }
  // Wall time at an accuracy: each method's fastest setting that reaches it, against GNNS's.
  for (const double level : {0.99, 0.995}) {
    auto fastestAt = [&](const std::string& series) {
      double best = 0;
      for (const auto& [qps, accuracy] : by_speed[series].points) {
        if (accuracy >= level) best = std::max(best, qps);
      }
      return best;
    };
    const double gnns = std::max(fastestAt("GNNS"), fastestAt("GNNS, entry words"));
    for (const std::string peer : {"exact, batched GEMM", "FLANN k-means tree", "FLANN kd-trees", "hnswlib HNSW",
                                   "hnswlib, Strata's kernel"}) {
      const double q = fastestAt(peer);
      if (q > 0 && gnns > 0)
        std::printf("at >= %.1f%% accuracy GNNS is %.2fx as fast as %s at its best (%.0f against %.0f queries/s)\n",
                    100 * level, gnns / q, peer.c_str(), gnns, q);
    }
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
  const bool cached = !args.vocabulary.empty() && std::filesystem::exists(args.vocabulary);
  const Vocabulary vocabulary = cached ? loadVocabulary(args.vocabulary) : trainVocabulary(train, o);
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  if (cached) {
    std::printf("vocabulary: %ld words loaded from %s\n", static_cast<long>(vocabulary.words.rows()),
                args.vocabulary.c_str());
  } else {
    std::printf("vocabulary: %ld words, %d Lloyd iterations and the word graph in %.1f s\n",
                static_cast<long>(vocabulary.words.rows()), args.iterations, seconds(start));
    if (!args.vocabulary.empty()) saveVocabulary(vocabulary, args.vocabulary);
  }
  std::printf("distance kernel: %s (one thread throughout)\n", simdLevelName(supportedSimdLevel()));
  if (args.part != "s") wordsTable(args, vocabulary, queries);
  if (args.part != "w") partsCF(args, vocabulary, features, images);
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
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows as they are measured, also into a file
  try {
    const Arguments args = parseArguments(argc, argv);
    const std::string dir = args.data + "/vision/descriptors/ann_sift10k/";
    if (!std::ifstream(dir + "siftsmall_base.fvecs")) return bench::missingData("quantize", dir);
    if (args.part == "a" || args.part == "all") partA(args, dir);
    if (args.part == "b" || args.part == "s" || args.part == "w" || args.part == "all") partB(args);
    if (args.part == "d" || args.part == "all") partD();
    if (args.part == "e" || args.part == "all") partE(args);
    return 0;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "quantize: %s\n", e.what());
    return 1;
  }
}
