// `strata optimize`: optimize a pose graph from a g2o/TORO file, or a generated one, and report the result.
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace strata::cli {

struct OptimizeArguments {
  std::string input;
  std::string output;
  std::string objective = "chi2";
  std::string init = "chordal";
  std::string solver = "gn";
  int max_iterations = 100;
  int threads = 0;
  bool json = false;
  bool skip_unknown_tags = false;
  bool synthetic = false;
  int rings = 50;
  int poses_per_ring = 50;
  std::uint64_t seed = 1;
  double translation_noise = 0.05;
  double rotation_noise = 0.01;
  bool verbose = false;
  std::string robust = "none";  // none, huber, cauchy, dcs or gnc (graduated non-convexity over the loop closures)
  bool all_edges_suspect = false;
  bool certify = false;         // SE-Sync's certificate of the solution
  double inlier_chi2 = 0;       // 0: the chi-square 99% quantile
  std::string rejected_path;    // where the rejected edges are listed
};

void addOptimizeCommand(CLI::App& app, OptimizeArguments& args);
// Returns the process exit status.
int runOptimize(const OptimizeArguments& args);

}  // namespace strata::cli
