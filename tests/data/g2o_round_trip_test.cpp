// Every real dataset survives write(read(f)): reading the written text gives the same graph.
#include <sstream>

#include <gtest/gtest.h>

#include "pose_graph_manifest.h"
#include "strata/io/g2o.h"
#include "test_data.h"

namespace strata {
namespace {

void expectSame(const PoseGraph2D& a, const PoseGraph2D& b) {
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (const auto& [id, p] : a.poses) EXPECT_EQ(p.vector(), b.poses.at(id).vector()) << id;
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t k = 0; k < a.edges.size(); ++k) {
    EXPECT_EQ(a.edges[k].measurement.vector(), b.edges[k].measurement.vector());
    EXPECT_EQ(a.edges[k].information, b.edges[k].information);
  }
  EXPECT_EQ(a.fixed, b.fixed);
}

void expectSame(const PoseGraph3D& a, const PoseGraph3D& b) {
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (const auto& [id, p] : a.poses) EXPECT_TRUE(p.isApprox(b.poses.at(id), 1e-15)) << id;
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t k = 0; k < a.edges.size(); ++k) {
    EXPECT_TRUE(a.edges[k].measurement.isApprox(b.edges[k].measurement, 1e-15));
    EXPECT_EQ(a.edges[k].information, b.edges[k].information);
  }
  EXPECT_EQ(a.fixed, b.fixed);
}

}  // namespace

TEST(G2oRoundTrip, EveryManifestDatasetReadsBackTheSame) {
  STRATA_REQUIRE_DATA_FILE(manifest, "posegraph/MANIFEST.tsv");
  for (const auto& entry : testing::readPoseGraphManifest(manifest)) {
    SCOPED_TRACE(entry.file);
    const PoseGraphFile original = readPoseGraph(testing::dataDirectory() + "/posegraph/" + entry.file);
    std::ostringstream text;
    std::visit([&](const auto& g) { writeG2o(text, g); }, original.graph);
    std::istringstream in(text.str());
    const PoseGraphFile again = parsePoseGraph(in, "written " + entry.file);
    ASSERT_EQ(original.graph.index(), again.graph.index());
    if (original.dimension() == 2) {
      expectSame(std::get<PoseGraph2D>(original.graph), std::get<PoseGraph2D>(again.graph));
    } else {
      expectSame(std::get<PoseGraph3D>(original.graph), std::get<PoseGraph3D>(again.graph));
    }
  }
}

}  // namespace strata
