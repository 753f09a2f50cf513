#include "optimize_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/graph/certificate.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/robust_pose_graph.h"
#include "strata/graph/synthetic_pose_graph.h"
#include "strata/io/g2o.h"

namespace strata::cli {
namespace {

struct Input {
  PoseGraphFile file;
  std::string name;
  PoseEstimates<SE3> ground_truth;  // only for generated graphs
};

Input loadInput(const OptimizeArguments& args) {
  Input in;
  if (args.synthetic) {
    SphereOptions sphere;
    sphere.rings = args.rings;
    sphere.poses_per_ring = args.poses_per_ring;
    sphere.seed = args.seed;
    sphere.translation_sigma = args.translation_noise;
    sphere.rotation_sigma = args.rotation_noise;
    SyntheticPoseGraph s = makeSpherePoseGraph(sphere);
    in.file.graph = std::move(s.graph);
    in.ground_truth = std::move(s.ground_truth);
    in.name = "synthetic sphere " + std::to_string(args.rings) + "x" + std::to_string(args.poses_per_ring) + " (seed " +
              std::to_string(args.seed) + ")";
    return in;
  }
  if (args.input.empty()) throw InvalidArgument("optimize needs an input file, or --synthetic");
  G2oReadOptions options;
  options.skip_unknown_tags = args.skip_unknown_tags;
  in.file = readPoseGraph(args.input, options);
  in.name = args.input;
  return in;
}

double positionRmse(const PoseEstimates<SE3>& estimate, const PoseEstimates<SE3>& truth) {
  double sum = 0;
  for (const auto& [id, pose] : truth) sum += (estimate.at(id).translation() - pose.translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

// The suspect and rejected edges (each with its ends and its line in the file); the rejected ones also listed in
// `path` when given, one "from to line" per line.
template <class PoseT>
nlohmann::json robustReport(const PoseGraph<PoseT>& graph, const RobustPoseGraphResult<PoseT>& robust,
                            const std::string& path) {
  nlohmann::json j;
  j["suspect_edges"] = robust.suspect.size();
  j["rejected_count"] = robust.rejected.size();
  j["gnc_steps"] = robust.steps;
  j["inlier_chi2"] = robust.threshold;
  nlohmann::json& rejected = j["rejected"] = nlohmann::json::array();
  for (std::size_t k : robust.rejected) {
    const auto& e = graph.edges[k];
    rejected.push_back({{"from", e.from}, {"to", e.to}, {"line", e.line}});
  }
  if (!path.empty()) {
    writeFileAtomically(path, [&](std::ostream& out) {
      out << "# edges rejected by strata optimize --robust: from to line\n";
      for (std::size_t k : robust.rejected) {
        const auto& e = graph.edges[k];
        out << e.from << ' ' << e.to << ' ' << e.line << '\n';
      }
    });
    j["rejected_file"] = path;
  }
  return j;
}

// SE-Sync's certificate for the solution, over the edges kept.
template <class PoseT>
nlohmann::json certificateReport(const PoseGraph<PoseT>& graph, const RobustPoseGraphResult<PoseT>& robust) {
  const Certificate c = certifySeSync(withoutEdges(graph, robust.rejected), robust.result.poses);
  return {{"certified", c.certified},
          {"converged", c.converged},
          {"min_eigenvalue", c.converged ? nlohmann::json(c.min_eigenvalue) : nlohmann::json(nullptr)},
          {"max_eigenvalue", c.max_eigenvalue},
          {"seconds", c.seconds},
          {"eigenvalue_seconds", c.eigenvalue_seconds}};
}

template <class PoseT>
nlohmann::json optimizeAndReport(const PoseGraph<PoseT>& graph, const Input& in, const OptimizeArguments& args,
                                 double load_seconds) {
  PoseGraphOptions options;
  options.objective = parseObjective(args.objective);
  options.initialization = parseInitialization(args.init);
  options.solver = parsePoseGraphSolver(args.solver);
  options.optimizer.max_iterations = args.max_iterations;
  options.optimizer.num_threads = args.threads;
  options.optimizer.verbose = args.verbose;
  if (::isatty(STDERR_FILENO) && !args.verbose) {
    options.optimizer.progress = [](const IterationProgress& p) {
      std::fprintf(stderr, "\r  iteration %d, cost %.10g, %.2f s   ", p.iteration, p.cost, p.seconds);
    };
  }
  GncOptions gnc;
  gnc.all_edges_suspect = args.all_edges_suspect;
  gnc.inlier_chi2 = args.inlier_chi2;
  const RobustPoseGraphResult<PoseT> robust =
      optimizeRobustPoseGraph(graph, options, parseRobustMethod(args.robust), gnc);
  const PoseGraphResult<PoseT>& r = robust.result;
  if (options.optimizer.progress) std::fprintf(stderr, "\r%60s\r", "");
  if (r.summary.termination == "FAILURE") throw Error("the solver failed: " + r.summary.message);

  nlohmann::json j;
  j["robust"] = args.robust;
  if (args.robust != "none") j["robust_report"] = robustReport(graph, robust, args.rejected_path);
  j["input"] = in.name;
  j["poses"] = r.poses.size();
  j["edges"] = graph.edges.size();
  j["dimension"] = PoseTraits<PoseT>::kDimension;
  j["objective"] = args.objective;
  j["init"] = args.init;
  j["solver"] = args.solver;
  j["initial_cost"] = r.summary.initial_cost;
  j["final_cost"] = r.summary.final_cost;
  j["chi2"] = r.chi2;
  j["sesync_cost"] = std::isfinite(r.sesync_cost) ? nlohmann::json(r.sesync_cost) : nlohmann::json(nullptr);
  j["iterations"] = r.summary.iterations;
  j["load_seconds"] = load_seconds;
  j["init_seconds"] = r.init_seconds;
  j["solve_seconds"] = r.solve_seconds;
  j["total_seconds"] = r.init_seconds + r.solve_seconds;
  j["converged"] = r.summary.converged;
  j["termination"] = r.summary.termination;
  if (args.certify) j["certificate"] = certificateReport(graph, robust);
  if constexpr (std::is_same_v<PoseT, SE3>) {
    if (!in.ground_truth.empty()) {
      j["position_rmse_initial"] = positionRmse(graph.poses, in.ground_truth);
      j["position_rmse"] = positionRmse(r.poses, in.ground_truth);
    }
  }
  if (!args.output.empty()) {
    PoseGraph<PoseT> out = graph;
    out.poses = r.poses;
    writeG2o(args.output, out);
    j["output"] = args.output;
  }
  j["message"] = r.summary.message;
  return j;
}

void printHuman(const nlohmann::json& j) {
  std::printf("strata optimize: %s\n", j["input"].get<std::string>().c_str());
  std::printf("  poses %zu, edges %zu, dimension %d\n", j["poses"].get<std::size_t>(), j["edges"].get<std::size_t>(),
              j["dimension"].get<int>());
  std::printf("  objective %s, initialization %s\n", j["objective"].get<std::string>().c_str(),
              j["init"].get<std::string>().c_str());
  std::printf("  cost %.10g -> %.10g   (chi2 %.10g, sesync %s)\n", j["initial_cost"].get<double>(),
              j["final_cost"].get<double>(), j["chi2"].get<double>(),
              j["sesync_cost"].is_null() ? "n/a (non-positive weights)"
                                         : std::to_string(j["sesync_cost"].get<double>()).c_str());
  std::printf("  iterations %d, init %.3f s, solve %.3f s, total %.3f s (reading %.3f s)\n", j["iterations"].get<int>(),
              j["init_seconds"].get<double>(), j["solve_seconds"].get<double>(), j["total_seconds"].get<double>(),
              j["load_seconds"].get<double>());
  std::printf("  termination %s: %s\n", j["termination"].get<std::string>().c_str(),
              j["message"].get<std::string>().c_str());
  if (j.contains("position_rmse")) {
    std::printf("  position RMSE vs ground truth: %.4f m before, %.4f m after\n",
                j["position_rmse_initial"].get<double>(), j["position_rmse"].get<double>());
  }
  if (j.contains("robust_report")) {
    const nlohmann::json& r = j["robust_report"];
    const std::string how = j["robust"] == "gnc"
                                ? " (" + std::to_string(r["gnc_steps"].get<int>()) + " GNC steps, inlier chi2 " +
                                      std::to_string(r["inlier_chi2"].get<double>()) + ")"
                                : " (weight below 1/2)";
    std::printf("  robust %s: %zu of %zu suspect edges rejected%s%s\n", j["robust"].get<std::string>().c_str(),
                r["rejected_count"].get<std::size_t>(), r["suspect_edges"].get<std::size_t>(), how.c_str(),
                r.contains("rejected_file") ? (", listed in " + r["rejected_file"].get<std::string>()).c_str() : "");
  }
  if (j.contains("certificate")) {
    const nlohmann::json& c = j["certificate"];
    std::printf("  certificate: %s (%.3f s)\n",
                c["certified"].get<bool>() ? "certified globally optimal"
                                           : "NOT certified: the solution may not be the global optimum",
                c["seconds"].get<double>());
    if (c["converged"].get<bool>()) {
      std::printf("    smallest eigenvalue off the gauge %.3g (spectral bound %.3g), %.3f s\n",
                  c["min_eigenvalue"].get<double>(), c["max_eigenvalue"].get<double>(),
                  c["eigenvalue_seconds"].get<double>());
    } else {
      std::printf("    smallest eigenvalue: the eigensolver did not converge\n");
    }
  }
  if (j.contains("output")) std::printf("  wrote %s\n", j["output"].get<std::string>().c_str());
}

}  // namespace

void addOptimizeCommand(CLI::App& app, OptimizeArguments& args) {
  CLI::App* cmd = app.add_subcommand("optimize", "Optimize a pose graph (g2o or TORO file, or --synthetic)");
  cmd->add_option("input", args.input, "Pose graph file (g2o: VERTEX_SE2/SE3:QUAT, EDGE_SE2/SE3:QUAT, FIX; TORO 2-D)");
  cmd->add_option("-o,--output", args.output, "Write the optimized graph here (g2o, written atomically)");
  cmd->add_option("--objective", args.objective, "chi2 (g2o's) or sesync (SE-Sync's certified objective)")
      ->check(CLI::IsMember({"chi2", "sesync"}));
  cmd->add_option("--init", args.init, "Initialization: chordal, odometry or file")
      ->check(CLI::IsMember({"chordal", "odometry", "file"}));
  cmd->add_option("--solver", args.solver,
                  "gn: Gauss-Newton (as g2o's), Levenberg-Marquardt if a step fails; lm: Levenberg-Marquardt")
      ->check(CLI::IsMember({"gn", "lm"}));
  cmd->add_option("--max-iterations", args.max_iterations, "Iteration limit (both solvers together)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args.threads, "Threads for Ceres (0: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args.json, "Print one JSON object as the last line of standard output");
  cmd->add_flag("--skip-unknown-tags", args.skip_unknown_tags, "Ignore lines with tags Strata does not read");
  cmd->add_flag("--synthetic", args.synthetic, "Optimize a generated noisy sphere instead of a file");
  cmd->add_option("--rings", args.rings, "Synthetic sphere: rings")->check(CLI::Range(2, 100000));
  cmd->add_option("--poses-per-ring", args.poses_per_ring, "Synthetic sphere: poses per ring")
      ->check(CLI::Range(3, 100000));
  cmd->add_option("--seed", args.seed, "Synthetic sphere: random seed");
  cmd->add_option("--translation-noise", args.translation_noise, "Synthetic sphere: translation sigma per axis [m]")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rotation-noise", args.rotation_noise, "Synthetic sphere: rotation sigma per axis [rad]")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--verbose", args.verbose, "Print Ceres' per-iteration log");
  cmd->add_option("--robust", args.robust,
                  "gnc: graduated non-convexity with a truncated least-squares loss over the loop closures (edges "
                  "between non-consecutive poses), rejecting those the rest of the graph contradicts; huber, cauchy, "
                  "dcs (dynamic covariance scaling): that robust loss on them; none")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "dcs", "gnc"}));
  cmd->add_flag("--certify", args.certify,
                "Check global optimality with SE-Sync's certificate (needs --objective sesync)");
  cmd->add_flag("--all-edges-suspect", args.all_edges_suspect, "GNC: treat the odometry edges as suspect too");
  cmd->add_option("--inlier-chi2", args.inlier_chi2,
                  "GNC: an edge whose chi2 exceeds this is an outlier (0: the chi-square 99% quantile)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--rejected", args.rejected_path, "GNC: list the rejected edges here (from to line)");
}

int runOptimize(const OptimizeArguments& args) {
  if (args.certify && args.objective != "sesync") {
    throw InvalidArgument("--certify certifies a minimum of the sesync objective: add --objective sesync");
  }
  const auto start = std::chrono::steady_clock::now();
  const Input in = loadInput(args);
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const std::string& w : in.file.warnings) std::cerr << "strata: warning: " << w << '\n';
  if (in.file.skipped_lines > 0)
    std::cerr << "strata: skipped " << in.file.skipped_lines << " lines with unknown tags\n";
  const nlohmann::json j =
      std::visit([&](const auto& graph) { return optimizeAndReport(graph, in, args, load_seconds); }, in.file.graph);
  printHuman(j);
  if (args.json) std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace strata::cli
