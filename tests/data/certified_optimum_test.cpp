// On the real datasets of ../shared/data/posegraph: the SE-Sync objective from the chordal initialization
// reaches the certified optimum f* listed in MANIFEST.tsv ("f* (clean parse)"): (f - f*) / f* <= 1e-6.
// The lower bound -1e-5 guards the objective itself: f far below a certified minimum would mean our objective is not
// SE-Sync's. (On parking-garage Strata ends 1.07e-6 below the listed f*; an independent evaluation of the formula at
// Strata's poses agrees with Strata's value, so the listed f* is slightly above the minimum of the clean-parse
// objective.)
#include <gtest/gtest.h>

#include "pose_graph_manifest.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/io/g2o.h"
#include "test_data.h"

namespace strata {
namespace {

double relativeGap(const std::string& path, double fstar, Objective objective = Objective::SeSync) {
  const PoseGraphFile file = readPoseGraph(path);
  PoseGraphOptions options;
  options.objective = objective;
  return std::visit(
      [&](const auto& g) {
        const auto r = optimizePoseGraph(g, options);
        return (r.sesync_cost - fstar) / fstar;
      },
      file.graph);
}

}  // namespace

TEST(CertifiedOptimum, TinyGrid3DReachesFStar) {
  STRATA_REQUIRE_DATA_FILE(path, "posegraph/SE-Sync/tinyGrid3D.g2o");
  const double gap = relativeGap(path, 18.5193664618);
  EXPECT_LE(gap, 1e-6);
  EXPECT_GE(gap, -1e-5);
}

TEST(CertifiedOptimum, SmallGrid3DReachesFStar) {
  STRATA_REQUIRE_DATA_FILE(path, "posegraph/SE-Sync/smallGrid3D.g2o");
  const double gap = relativeGap(path, 1025.39805563);
  EXPECT_LE(gap, 1e-6);
  EXPECT_GE(gap, -1e-5);
}

TEST(CertifiedOptimum, EveryManifestDatasetReachesFStar) {
  STRATA_REQUIRE_DATA_FILE(manifest, "posegraph/MANIFEST.tsv");
  const auto rows = testing::readPoseGraphManifest(manifest);
  ASSERT_GE(rows.size(), 11u);
  for (const testing::ManifestEntry& row : rows) {
    const double gap = relativeGap(testing::dataDirectory() + "/posegraph/" + row.file, row.fstar);
    EXPECT_LE(gap, 1e-6) << row.file << ": relative gap " << gap;
    EXPECT_GE(gap, -1e-5) << row.file << ": relative gap " << gap;
  }
}

}  // namespace strata
