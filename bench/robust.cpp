// bench/robust: pose-graph back ends against wrong loop closures, on the shared standard datasets.
//
// For each dataset (2-D: intel, CSAIL, M3500, manhattan; 3-D: parking-garage, sphere2500) the outlier-free optimum
// is the reference; wrong loops are added (outlier_loops.h) as 10% ... 90% of the loop closures, either random
// (random pairs, random relative poses) or in groups of mutually consistent ones (perceptual aliasing), for several
// seeds; each method (none, huber, cauchy, dcs, gnc) optimizes the corrupted graph from the chordal
// initialization. Per run: the position RMSE to the reference after a rigid alignment, over the trajectory's RMS
// radius (the acceptance line is 1%); the share of the wrong loops rejected and of the true loops kept (for the
// M-estimators: final weight below or above 1/2); the time; for GNC, its truncated least-squares cost over that of
// the outlier-free optimum (below 1: the objective prefers the wrong loops). Prints every run, then per kind, method
// and fraction the mean and the worst, and writes PNG plots of the mean error against the fraction.
//
//   robust [--data DIR] [--only NAME[,NAME]] [--fractions 0.1,0.3,...] [--seeds N] [--first-seed S]
//          [--kinds random,groups] [--methods none,huber,...] [--group-size G] [--png PREFIX]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "arguments.h"
#include "bench_data.h"
#include "plot.h"
#include "strata/core/errors.h"
#include "strata/graph/linear_algebra_threads.h"
#include "strata/graph/outlier_loops.h"
#include "strata/graph/robust_pose_graph.h"
#include "strata/io/g2o.h"

namespace {

using namespace strata;

struct Arguments {
  std::string data = bench::dataDirectory();
  std::vector<std::string> only;
  std::vector<double> fractions{0.1, 0.3, 0.5, 0.7, 0.9};
  int seeds = 2;
  int first_seed = 1;  // seeds first_seed ... first_seed + seeds - 1
  std::vector<std::string> kinds{"random", "groups"};
  std::vector<std::string> methods{"none", "huber", "cauchy", "dcs", "gnc"};
  int group_size = 10;
  std::string png = "robust";
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  bench::ArgumentReader in(argc, argv, "bench/robust.cpp");
  while (in.next()) {
    if (in.is("--data")) a.data = in.value();
    else if (in.is("--only")) a.only = bench::splitList(in.value());
    else if (in.is("--fractions")) {
      a.fractions.clear();
      for (const std::string& f : bench::splitList(in.value())) a.fractions.push_back(std::stod(f));
    } else if (in.is("--seeds")) a.seeds = std::max(1, in.integer());
    else if (in.is("--first-seed")) a.first_seed = std::max(1, in.integer());
    else if (in.is("--kinds")) a.kinds = bench::splitList(in.value());
    else if (in.is("--methods")) a.methods = bench::splitList(in.value());
    else if (in.is("--group-size")) a.group_size = std::max(2, in.integer());
    else if (in.is("--png")) a.png = in.value();
    else in.unknown();
  }
  for (const std::string& m : a.methods) parseRobustMethod(m);
  for (const std::string& k : a.kinds) {
    if (k != "random" && k != "groups") throw InvalidArgument("unknown outlier kind " + k);
  }
  return a;
}

struct Dataset {
  const char* name;
  const char* path;  // under the data folder
};
constexpr Dataset kDatasets[] = {{"intel", "posegraph/SE-Sync/intel.g2o"},
                                 {"CSAIL", "posegraph/SE-Sync/CSAIL.g2o"},
                                 {"M3500", "posegraph/nano-pgo/input_M3500_g2o.g2o"},
                                 {"manhattan", "posegraph/SE-Sync/manhattan.g2o"},
                                 {"parking-garage", "posegraph/SE-Sync/parking-garage.g2o"},
                                 {"sphere2500", "posegraph/SE-Sync/sphere2500.g2o"}};

template <class PoseT>
Eigen::MatrixXd positions(const PoseEstimates<PoseT>& poses) {
  const int d = PoseTraits<PoseT>::kDimension;
  Eigen::MatrixXd m(d, static_cast<Eigen::Index>(poses.size()));
  Eigen::Index i = 0;
  for (const auto& [id, p] : poses) m.col(i++) = p.translation();
  return m;
}

// Position RMSE of `estimate` against `reference` after the rigid motion that best aligns them (Umeyama, no
// scale), and the reference's RMS distance from its centroid.
template <class PoseT>
std::pair<double, double> alignedRmse(const PoseEstimates<PoseT>& estimate, const PoseEstimates<PoseT>& reference) {
  const Eigen::MatrixXd a = positions(estimate), b = positions(reference);
  const Eigen::MatrixXd T = Eigen::umeyama(a, b, false);
  const int d = static_cast<int>(a.rows());
  const Eigen::MatrixXd moved = (T.topLeftCorner(d, d) * a).colwise() + T.topRightCorner(d, 1).col(0);
  const double n = static_cast<double>(a.cols());
  const double rmse = std::sqrt((moved - b).squaredNorm() / n);
  const double radius = std::sqrt((b.colwise() - b.rowwise().mean()).squaredNorm() / n);
  return {rmse, radius};
}

// The truncated least-squares cost that GNC minimizes, at `poses`: each edge's chi2, the suspect ones' (indices in
// `suspect`) capped at c2.
template <class PoseT>
double truncatedCost(const PoseGraph<PoseT>& graph, const PoseEstimates<PoseT>& poses,
                     const std::vector<std::size_t>& suspect, double c2) {
  const std::set<std::size_t> capped(suspect.begin(), suspect.end());
  double cost = 0;
  PoseGraph<PoseT> one;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    one.edges = {e};
    const double chi2 = evaluateObjective(one, Objective::Chi2, {{e.from, poses.at(e.from)}, {e.to, poses.at(e.to)}});
    cost += capped.count(k) ? std::min(chi2, c2) : chi2;
  }
  return cost;
}

struct Run {
  std::string dataset, kind, method;
  double fraction = 0;
  int seed = 0;
  double error = 0;             // RMSE over radius
  double outliers_rejected = 0; // shares
  double inliers_kept = 0;
  double seconds = 0;
  // GNC only: its truncated cost over that of the outlier-free optimum at the same threshold; below 1, the
  // objective itself prefers the wrong loops, and no solver of it would reject them
  double truncated_ratio = std::nan("");
};

template <class PoseT>
void benchDataset(const std::string& name, const PoseGraph<PoseT>& graph, const Arguments& args,
                  std::vector<Run>& runs) {
  PoseGraphOptions options;
  options.optimizer.num_threads = 1;
  const PoseGraphResult<PoseT> clean = optimizePoseGraph(graph, options);
  const std::size_t true_loops = countLoopClosures(graph);
  std::fprintf(stderr, "%s: %zu poses, %zu edges, %zu loop closures\n", name.c_str(), clean.poses.size(),
               graph.edges.size(), true_loops);
  for (const std::string& kind : args.kinds) {
    for (double fraction : args.fractions) {
      for (int seed = args.first_seed; seed < args.first_seed + args.seeds; ++seed) {
        OutlierLoopOptions o;
        o.fraction = fraction;
        o.seed = static_cast<std::uint64_t>(seed);
        o.group_size = kind == "groups" ? args.group_size : 1;
        const CorruptedPoseGraph<PoseT> c = addOutlierLoops(graph, clean.poses, o);
        const std::set<std::size_t> outliers(c.outliers.begin(), c.outliers.end());
        for (const std::string& method : args.methods) {
          const auto start = std::chrono::steady_clock::now();
          const RobustPoseGraphResult<PoseT> r =
              optimizeRobustPoseGraph(c.graph, options, parseRobustMethod(method));
          Run run{name, kind, method, fraction, seed};
          run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const auto [rmse, radius] = alignedRmse(r.result.poses, clean.poses);
          run.error = rmse / radius;
          std::size_t out_rejected = 0, in_rejected = 0;
          for (std::size_t k : r.rejected) (outliers.count(k) ? out_rejected : in_rejected) += 1;
          run.outliers_rejected = outliers.empty() ? 1.0 : double(out_rejected) / double(outliers.size());
          run.inliers_kept = true_loops == 0 ? 1.0 : 1.0 - double(in_rejected) / double(true_loops);
          if (method == "gnc") {
            run.truncated_ratio = truncatedCost(c.graph, r.result.poses, r.suspect, r.threshold) /
                                  truncatedCost(c.graph, clean.poses, r.suspect, r.threshold);
          }
          std::printf("%-15s %-7s %4.0f%% seed %d %-7s error %9.5f  outliers rejected %6.2f%%  inliers kept "
                      "%6.2f%%  %8.2f s",
                      name.c_str(), kind.c_str(), 100 * fraction, seed, method.c_str(), run.error,
                      100 * run.outliers_rejected, 100 * run.inliers_kept, run.seconds);
          if (method == "gnc") std::printf("  truncated cost / clean optimum's %.4f", run.truncated_ratio);
          std::printf("\n");
          std::fflush(stdout);
          runs.push_back(run);
        }
      }
    }
  }
}

void summarize(const std::vector<Run>& runs, const Arguments& args) {
  std::printf("\nper kind, method and outlier fraction, over datasets and seeds (error: RMSE / radius):\n");
  std::printf("%-7s %-7s %5s  %5s  %10s %10s  %9s %9s  %9s %9s  %8s\n", "kind", "method", "frac", "runs",
              "err mean", "err worst", "rej mean", "rej worst", "kept mean", "kept wrst", "s mean");
  for (const std::string& kind : args.kinds) {
    std::vector<bench::Series> series;
    for (const std::string& method : args.methods) {
      bench::Series s{method, {}};
      for (double fraction : args.fractions) {
        int n = 0, within = 0;
        double err = 0, err_worst = 0, rej = 0, rej_worst = 1, kept = 0, kept_worst = 1, secs = 0;
        for (const Run& r : runs) {
          if (r.kind != kind || r.method != method || r.fraction != fraction) continue;
          ++n;
          err += r.error;
          err_worst = std::max(err_worst, r.error);
          within += r.error <= 0.01;
          rej += r.outliers_rejected;
          rej_worst = std::min(rej_worst, r.outliers_rejected);
          kept += r.inliers_kept;
          kept_worst = std::min(kept_worst, r.inliers_kept);
          secs += r.seconds;
        }
        if (n == 0) continue;
        std::printf("%-7s %-7s %4.0f%%  %5d  %10.5f %10.5f  %8.2f%% %8.2f%%  %8.2f%% %8.2f%%  %8.2f   (%d of %d "
                    "within 1%%)\n",
                    kind.c_str(), method.c_str(), 100 * fraction, n, err / n, err_worst, 100 * rej / n,
                    100 * rej_worst, 100 * kept / n, 100 * kept_worst, secs / n, within, n);
        s.points.push_back({fraction, err / n});
      }
      series.push_back(s);
    }
    const std::string path = args.png + "_" + kind + ".png";
    bench::writeLogXPlot(path, "Mean position error / trajectory radius, " + kind + " wrong loops",
                         "share of loop closures that are wrong", "error / radius", series, 0, 1.5);
    std::printf("wrote %s\n", path.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parseArguments(argc, argv);
    strata::setLinearAlgebraThreads(1);  // as the strata tool runs
    std::vector<Run> runs;
    for (const Dataset& d : kDatasets) {
      if (!args.only.empty() && std::find(args.only.begin(), args.only.end(), d.name) == args.only.end()) continue;
      const std::string path = (std::filesystem::path(args.data) / d.path).string();
      if (!std::filesystem::exists(path)) return bench::missingData("robust", path);
      const PoseGraphFile file = readPoseGraph(path);
      std::visit([&](const auto& g) { benchDataset(d.name, g, args, runs); }, file.graph);
    }
    summarize(runs, args);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robust: %s\n", e.what());
    return 1;
  }
}
