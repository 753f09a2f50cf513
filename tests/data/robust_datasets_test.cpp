// On the real datasets of ../shared/data/posegraph: the pose-graph solvers and GNC where the synthetic graphs of the
// unit tests cannot reach (real noise, real information matrices, thousands of loops).
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "pose_graph_manifest.h"
#include "strata/graph/outlier_loops.h"
#include "strata/graph/robust_pose_graph.h"
#include "strata/io/g2o.h"
#include "test_data.h"

namespace strata {
namespace {

// Gauss-Newton (the default) reaches Levenberg-Marquardt's chi2 on its own.
template <class PoseT>
void expectSolversAgree(const PoseGraph<PoseT>& graph, const std::string& name) {
  PoseGraphOptions options;
  const auto gn = optimizePoseGraph(graph, options);
  options.solver = PoseGraphSolver::LevenbergMarquardt;
  const auto lm = optimizePoseGraph(graph, options);
  EXPECT_TRUE(gn.summary.converged) << name << ": " << gn.summary.toString();
  EXPECT_EQ(gn.summary.message.find("then Levenberg-Marquardt"), std::string::npos) << name;
  EXPECT_LE(gn.chi2, lm.chi2 * (1 + 1e-8)) << name;
  EXPECT_GE(gn.chi2, lm.chi2 * (1 - 1e-6)) << name;
}

// GNC on the dataset with wrong loops added (a `fraction` of the loops, random, `seed`): the line, 99% of
// the wrong loops rejected, 99% of the true ones kept, and positions within 1% of the RMS radius of the outlier-free
// optimum (both solutions hold the same anchor, so no alignment is needed).
template <class PoseT>
void expectGncRecovers(const std::string& path, double fraction, std::uint64_t seed) {
  const PoseGraph<PoseT> clean = std::get<PoseGraph<PoseT>>(readPoseGraph(path).graph);
  const auto reference = optimizePoseGraph(clean, PoseGraphOptions{});
  OutlierLoopOptions o;
  o.fraction = fraction;
  o.seed = seed;
  const CorruptedPoseGraph<PoseT> corrupted = addOutlierLoops(clean, reference.poses, o);
  const auto r = optimizeRobustPoseGraph(corrupted.graph, PoseGraphOptions{}, RobustMethod::Gnc);

  const std::set<std::size_t> outliers(corrupted.outliers.begin(), corrupted.outliers.end());
  std::size_t wrong_rejected = 0, true_rejected = 0;
  for (std::size_t k : r.rejected) (outliers.count(k) ? wrong_rejected : true_rejected)++;
  const double true_loops = static_cast<double>(r.suspect.size() - outliers.size());
  EXPECT_GE(wrong_rejected, 0.99 * static_cast<double>(outliers.size()))
      << wrong_rejected << " of " << outliers.size() << " wrong loops rejected";
  EXPECT_LE(true_rejected, 0.01 * true_loops) << true_rejected << " of " << true_loops << " true loops rejected";
  double radius2 = 0, error2 = 0;
  Eigen::Matrix<double, PoseTraits<PoseT>::kDimension, 1> centroid = decltype(centroid)::Zero();
  for (const auto& [id, p] : reference.poses) centroid += p.translation();
  centroid /= static_cast<double>(reference.poses.size());
  for (const auto& [id, p] : reference.poses) {
    radius2 += (p.translation() - centroid).squaredNorm();
    error2 += (r.result.poses.at(id).translation() - p.translation()).squaredNorm();
  }
  EXPECT_LE(std::sqrt(error2 / radius2), 0.01);
}

}  // namespace

TEST(RealPoseGraphs, GaussNewtonReachesLevenbergMarquardtsChi2OnEveryManifestDataset) {
  STRATA_REQUIRE_DATA_FILE(manifest, "posegraph/MANIFEST.tsv");
  const auto rows = testing::readPoseGraphManifest(manifest);
  ASSERT_GE(rows.size(), 11u);
  for (const testing::ManifestEntry& row : rows) {
    const PoseGraphFile file = readPoseGraph(testing::dataDirectory() + "/posegraph/" + row.file);
    std::visit([&](const auto& g) { expectSolversAgree(g, row.file); }, file.graph);
  }
}

// Manhattan is where GNC's first weights (the relaxation's residuals, bent by the wrong loops) reject whole regions
// of true loops; the re-admission must bring them back (before the graduated re-admission: 97% kept at 10% wrong
// loops, 85% at 50%). 30% random wrong loops, seed 3; one of the 837 wrong loops is taken in.
TEST(RealPoseGraphs, GncOnManhattanRejectsTheWrongLoopsAndKeepsTheTrueOnes) {
  STRATA_REQUIRE_DATA_FILE(path, "posegraph/SE-Sync/manhattan.g2o");
  expectGncRecovers<Pose2>(path, 0.3, 3);
}

// Parking-garage's information matrices are far more pessimistic than its noise, so GNC recalibrates its threshold
// from the loops it kept. With 70% wrong loops (seed 1), re-admitting at the file's threshold took in 38 wrong
// loops that fit within it; a fence taken after that kept the file's threshold, and the map bent by 0.96 of its
// radius.
TEST(RealPoseGraphs, GncOnParkingGarageWithSeventyPercentWrongLoopsRecalibrates) {
  STRATA_REQUIRE_DATA_FILE(path, "posegraph/SE-Sync/parking-garage.g2o");
  expectGncRecovers<SE3>(path, 0.7, 1);
}

}  // namespace strata
