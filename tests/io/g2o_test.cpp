#include "strata/io/g2o.h"

#include <sstream>

#include <gtest/gtest.h>

#include "strata/core/errors.h"

namespace strata {
namespace {

PoseGraphFile parse(const std::string& text, G2oReadOptions options = {}) {
  std::istringstream in(text);
  return parsePoseGraph(in, "test.g2o", options);
}

// The ParseError message for text, or "" when it parses.
std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

const char* kSmall3D =
    "# a comment line\n"
    "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
    "\n"
    "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 2   # unnormalized quaternion\n"
    "FIX 0\n"
    "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 4 0 0 4 0 4\n";

}  // namespace

TEST(G2oReader, Reads3DVerticesEdgesAndFix) {
  const PoseGraphFile f = parse(kSmall3D);
  ASSERT_EQ(f.dimension(), 3);
  const auto& g = std::get<PoseGraph3D>(f.graph);
  EXPECT_EQ(g.poses.size(), 2u);
  ASSERT_EQ(g.edges.size(), 1u);
  EXPECT_EQ(g.edges[0].line, 6u);
  EXPECT_EQ(g.edges[0].information(3, 3), 4.0);
  EXPECT_EQ(g.fixed.count(0), 1u);
  EXPECT_NEAR(g.poses.at(1).rotation().quaternion().norm(), 1.0, 1e-15);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(G2oReader, Reads2DAndToroWithTheirInformationOrders) {
  const auto g2o = parse("EDGE_SE2 0 1 1 2 0.5 11 12 13 22 23 33\n");
  const auto toro = parse("EDGE2 0 1 1 2 0.5 11 12 22 33 13 23\n");
  const auto& a = std::get<PoseGraph2D>(g2o.graph).edges[0];
  const auto& b = std::get<PoseGraph2D>(toro.graph).edges[0];
  EXPECT_EQ(a.information, b.information);
  EXPECT_EQ(a.information(0, 2), 13);
  EXPECT_EQ(a.information(2, 1), 23);
  EXPECT_TRUE(std::get<PoseGraph2D>(g2o.graph).poses.empty());
  EXPECT_EQ(std::get<PoseGraph2D>(g2o.graph).poseIds(), (std::vector<std::uint64_t>{0, 1}));
}

TEST(G2oReader, ReadsTheNumberFormsStrtodReads) {
  std::istringstream in("VERTEX_SE2 0 +1.5 0x1p3 -2.5e-1\n");
  const PoseGraphFile g2o = parsePoseGraph(in, "test.g2o");
  const Pose2& p = std::get<PoseGraph2D>(g2o.graph).poses.at(0);
  EXPECT_EQ(p.x(), 1.5);
  EXPECT_EQ(p.y(), 8.0);
  EXPECT_EQ(p.theta(), -0.25);
}

TEST(G2oReader, NamesFileLineAndProblemOfMalformedLines) {
  const std::string v = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\n";
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 1 1 2 0.5 1 0 0 1 0\n"), "test.g2o:3: EDGE_SE2 needs 11 numbers, found 10");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 1 1 x 0.5 1 0 0 1 0 1\n"), "test.g2o:3: EDGE_SE2: field 4 'x' is not a number");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 1 1 nan 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: EDGE_SE2: field 4 'nan' is NaN or infinite");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 1 inf 1 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: EDGE_SE2: field 3 'inf' is NaN or infinite");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 1 1e999 1 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: EDGE_SE2: field 3 '1e999' is NaN or infinite");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 1 1.5x 1 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: EDGE_SE2: field 3 '1.5x' is not a number");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 +0 1 1 1 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: EDGE_SE2: '+0' is not a pose id (a non-negative integer)");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 0 7 1 1 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: edge 0-7 refers to pose 7, which has no vertex line");
  EXPECT_EQ(errorOf("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 0\n"), "test.g2o:1: VERTEX_SE3:QUAT: zero quaternion");
  EXPECT_EQ(errorOf(v + "EDGE_SE2 -1 1 1 1 0.5 1 0 0 1 0 1\n"),
            "test.g2o:3: EDGE_SE2: '-1' is not a pose id (a non-negative integer)");
  EXPECT_EQ(errorOf("VERTEX_SE2 99999999999999999999 0 0 0\n"),
            "test.g2o:1: VERTEX_SE2: '99999999999999999999' is not a pose id (a non-negative integer)");
  EXPECT_EQ(errorOf("VERTEX_SE2 720575940379279360 0 0 0\n"),
            "test.g2o:1: VERTEX_SE2: pose id 720575940379279360 exceeds the largest supported id 2^56-1");
  EXPECT_EQ(errorOf(v + "VERTEX_SE2 1 0 0 0\n"), "test.g2o:3: pose 1 already defined at line 2");
  EXPECT_EQ(errorOf("EDGE_SE3:QUAT 0 1 " + std::string(60, ' ') + "\n"),
            "test.g2o:1: EDGE_SE3:QUAT needs 30 numbers, found 2");
  EXPECT_EQ(errorOf(v + "FIX 9\n"), "test.g2o:3: FIX refers to pose 9, which does not exist");
  EXPECT_EQ(errorOf(""), "test.g2o: no vertices or edges found");
  EXPECT_EQ(errorOf("EDGE_SE2 3 3 1 1 0.5 1 0 0 1 0 1\n"), "test.g2o:1: EDGE_SE2 connects pose 3 to itself");
}

TEST(G2oReader, MixingDimensionsIsAnError) {
  EXPECT_EQ(errorOf("VERTEX_SE2 0 0 0 0\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n"),
            "test.g2o:2: VERTEX_SE3:QUAT is 3-D, but line 1 made this a 2-D file");
}

TEST(G2oReader, UnknownTagsAreErrorsUnlessSkipped) {
  const std::string text = "VERTEX_SE2 0 0 0 0\nVERTEX_XY 5 1 2\nVERTEX_SE2 1 1 0 0\n";
  EXPECT_EQ(errorOf(text), "test.g2o:2: unknown tag 'VERTEX_XY' (skip unknown tags to ignore it)");
  G2oReadOptions skip;
  skip.skip_unknown_tags = true;
  const PoseGraphFile f = parse(text, skip);
  EXPECT_EQ(f.skipped_lines, 1u);
  EXPECT_EQ(std::get<PoseGraph2D>(f.graph).poses.size(), 2u);
}

TEST(G2oReader, WarnsAboutInformationThatIsNotPositiveDefinite) {
  const PoseGraphFile f = parse(
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 1 2 1 0 0 1 0 0 -1 0 1\n"
      "EDGE_SE2 2 3 1 0 0 1 0 0 1 0 0\n");
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("2 edges"), std::string::npos) << f.warnings[0];
  EXPECT_NE(f.warnings[0].find("lines 2 3"), std::string::npos) << f.warnings[0];
  // The file's values are kept as they are.
  EXPECT_EQ(std::get<PoseGraph2D>(f.graph).edges[1].information(1, 1), -1);
}

TEST(G2oWriter, RoundTripsExactly) {
  for (const std::string& text : {std::string(kSmall3D), std::string("VERTEX_SE2 0 0.1 0.2 3.0\nVERTEX_SE2 4 1 2 -1\n"
                                                                     "FIX 4\nEDGE_SE2 0 4 0.3 -1e-7 0.123456789 "
                                                                     "44.6 -7.9 0 376.5 0 9745.7\n")}) {
    const PoseGraphFile a = parse(text);
    std::ostringstream out;
    std::visit([&](const auto& g) { writeG2o(out, g); }, a.graph);
    const PoseGraphFile b = parse(out.str());
    std::ostringstream again;
    std::visit([&](const auto& g) { writeG2o(again, g); }, b.graph);
    EXPECT_EQ(out.str(), again.str());
    ASSERT_EQ(a.dimension(), b.dimension());
    if (a.dimension() == 2) {
      const auto &ga = std::get<PoseGraph2D>(a.graph), &gb = std::get<PoseGraph2D>(b.graph);
      EXPECT_EQ(ga.fixed, gb.fixed);
      for (const auto& [id, p] : ga.poses) EXPECT_EQ(p.vector(), gb.poses.at(id).vector());
      EXPECT_EQ(ga.edges[0].information, gb.edges[0].information);
      EXPECT_EQ(ga.edges[0].measurement.vector(), gb.edges[0].measurement.vector());
    } else {
      const auto &ga = std::get<PoseGraph3D>(a.graph), &gb = std::get<PoseGraph3D>(b.graph);
      EXPECT_EQ(ga.fixed, gb.fixed);
      for (const auto& [id, p] : ga.poses) EXPECT_TRUE(p.isApprox(gb.poses.at(id), 1e-15));
      EXPECT_EQ(ga.edges[0].information, gb.edges[0].information);
    }
  }
}

TEST(G2oReader, AcceptsWindowsLineEndingsAndTabs) {
  const PoseGraphFile f = parse("VERTEX_SE2\t0 0 0 0\r\nVERTEX_SE2 1 1 0 0\r\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\r\n");
  EXPECT_EQ(std::get<PoseGraph2D>(f.graph).edges.size(), 1u);
}

TEST(G2oReader, MissingFileIsAnIoError) { EXPECT_THROW(readPoseGraph("/nonexistent/dir/graph.g2o"), IoError); }

}  // namespace strata
