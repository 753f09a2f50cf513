// bench/pgo: every dataset of ../shared/data/posegraph/MANIFEST.tsv, both objectives, against the certified
// optimum f*, and (chi2) against the Ceres-example-style autodiff peer from the same initialization.
//
//   pgo [--data DIR] [--only NAME] [--repeat N] [--threads N]
//
// Times are the best of --repeat runs (default 3). "gap" is (f - f*) / f* of the SE-Sync objective.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "arguments.h"
#include "bench_data.h"
#include "ceres_autodiff_baseline.h"
#include "pose_graph_manifest.h"
#include "strata/core/errors.h"
#include "strata/graph/linear_algebra_threads.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/io/g2o.h"

namespace {

using namespace strata;

struct Arguments {
  std::string data = bench::dataDirectory();
  std::string only;
  int repeat = 3;
  int threads = 0;
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  bench::ArgumentReader in(argc, argv, "bench/pgo.cpp");
  while (in.next()) {
    if (in.is("--data")) a.data = in.value();
    else if (in.is("--only")) a.only = in.value();
    else if (in.is("--repeat")) a.repeat = std::max(1, in.integer());
    else if (in.is("--threads")) a.threads = in.integer();
    else in.unknown();
  }
  return a;
}

struct Row {
  std::string name, objective;
  std::size_t poses = 0, edges = 0;
  double final_cost = 0, fstar = NAN, gap = NAN, chi2 = 0;
  int iterations = 0;
  double init = 1e300, solve = 1e300;
  bool converged = false;
  // Peer (chi2 only)
  double peer_chi2 = NAN, peer_seconds = NAN;
  int peer_iterations = 0;
};

template <class PoseT>
Row runStrata(const PoseGraph<PoseT>& g, Objective objective, const Arguments& args) {
  Row row;
  row.objective = toString(objective);
  row.poses = g.poseIds().size();
  row.edges = g.edges.size();
  PoseGraphOptions options;
  options.objective = objective;
  options.optimizer.num_threads = args.threads;
  for (int k = 0; k < args.repeat; ++k) {
    const auto r = optimizePoseGraph(g, options);
    row.final_cost = r.summary.final_cost;
    row.chi2 = r.chi2;
    row.iterations = r.summary.iterations;
    row.converged = r.summary.converged;
    row.gap = r.sesync_cost;
    row.init = std::min(row.init, r.init_seconds);
    row.solve = std::min(row.solve, r.solve_seconds);
  }
  return row;
}

template <class PoseT>
void runPeer(const PoseGraph<PoseT>& g, const Arguments& args, Row* row) {
  const auto initial = initialPoses(g, Initialization::Chordal, Objective::Chi2);
  row->peer_seconds = 1e300;
  for (int k = 0; k < args.repeat; ++k) {
    const bench::BaselineResult b = bench::solveWithCeresAutodiff(g, initial, args.threads > 0 ? args.threads : 2);
    row->peer_chi2 = b.chi2;
    row->peer_iterations = b.iterations;
    row->peer_seconds = std::min(row->peer_seconds, b.solve_seconds);
  }
}

void printHeader() {
  std::printf("%-28s %6s %6s %-7s %16s %16s %10s %14s %4s %7s %7s %7s | %14s %4s %7s %6s\n", "dataset", "poses",
              "edges", "object", "final cost", "certified f*", "rel gap", "chi2", "it", "init s", "solve s", "total s",
              "peer chi2", "it", "peer s", "ratio");
}

void printRow(const Row& r) {
  char gap[16] = "         -";  // the gap to f* is meaningful for the SE-Sync objective only
  if (r.objective == "sesync") std::snprintf(gap, sizeof gap, "%10.2e", r.gap);
  std::printf("%-28s %6zu %6zu %-7s %16.10g %16.10g %10s %14.8g %4d %7.3f %7.3f %7.3f", r.name.c_str(), r.poses,
              r.edges, r.objective.c_str(), r.final_cost, r.fstar, gap, r.chi2, r.iterations, r.init, r.solve,
              r.init + r.solve);
  if (std::isfinite(r.peer_seconds)) {
    std::printf(" | %14.8g %4d %7.3f %5.1fx", r.peer_chi2, r.peer_iterations, r.peer_seconds,
                r.peer_seconds / (r.init + r.solve));
  } else {
    std::printf(" | %14s %4s %7s %6s", "", "", "", "");
  }
  std::printf("%s\n", r.converged ? "" : "  (not converged)");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parseArguments(argc, argv);
    strata::setLinearAlgebraThreads(1);  // as the strata tool runs
    const std::string manifest = args.data + "/posegraph/MANIFEST.tsv";
    if (!std::ifstream(manifest)) return bench::missingData("pgo", manifest);
    const auto datasets = testing::readPoseGraphManifest(manifest);
    const bool tty = ::isatty(STDERR_FILENO);
    std::printf(
        "bench/pgo: Strata (chordal initialization) vs certified optima, and chi2 vs the Ceres-example "
        "autodiff peer from the same initialization. Times: best of %d.\n",
        args.repeat);
    printHeader();
    int done = 0, failures = 0;
    for (const testing::ManifestEntry& d : datasets) {
      ++done;
      if (!args.only.empty() && d.file.find(args.only) == std::string::npos) continue;
      if (tty) std::fprintf(stderr, "\r[%d/%zu] %-40s", done, datasets.size(), d.file.c_str());
      const PoseGraphFile file = readPoseGraph(args.data + "/posegraph/" + d.file);
      if (tty) std::fprintf(stderr, "\r%60s\r", "");
      for (Objective objective : {Objective::SeSync, Objective::Chi2}) {
        Row row = std::visit([&](const auto& g) { return runStrata(g, objective, args); }, file.graph);
        row.name = d.file;
        row.fstar = d.fstar;
        row.gap = (row.gap - d.fstar) / d.fstar;
        if (objective == Objective::Chi2) std::visit([&](const auto& g) { runPeer(g, args, &row); }, file.graph);
        if (objective == Objective::SeSync && !(row.gap <= 1e-6)) ++failures;
        printRow(row);
      }
    }
    std::printf("datasets whose SE-Sync objective missed f* by more than 1e-6 relative: %d\n", failures);
    return failures == 0 ? 0 : 2;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "pgo: %s\n", e.what());
    return 1;
  }
}
