// Reading and writing pose graphs in g2o's text format (and TORO's 2-D format).
//
// Read: VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX; TORO's VERTEX2 and EDGE2 (information
// order xx xy yy tt xt yt). Blank lines and '#' comments are skipped, quaternions normalized. Files without
// vertex lines are allowed (the poses are then the edges' ends, to be initialized). Every problem that makes
// a line unusable is a ParseError naming the file and line; information matrices that are not positive
// definite are kept as they are and reported as one warning.
// Write: g2o format with 17 significant digits, so that read(write(g)) == g; files are written atomically.
#pragma once

#include <iosfwd>
#include <string>
#include <variant>
#include <vector>

#include "strata/graph/pose_graph.h"

namespace strata {

struct G2oReadOptions {
  bool skip_unknown_tags = false;  // otherwise an unknown tag is an error
};

struct PoseGraphFile {
  std::variant<PoseGraph2D, PoseGraph3D> graph;
  std::vector<std::string> warnings;
  std::size_t skipped_lines = 0;  // lines with unknown tags, when skipping them

  int dimension() const { return graph.index() == 0 ? 2 : 3; }
};

// Throws ParseError (bad content) or IoError (cannot open).
PoseGraphFile readPoseGraph(const std::string& path, const G2oReadOptions& options = {});
// The same from a stream; name is used in messages.
PoseGraphFile parsePoseGraph(std::istream& in, const std::string& name, const G2oReadOptions& options = {});

void writeG2o(std::ostream& out, const PoseGraph2D& graph);
void writeG2o(std::ostream& out, const PoseGraph3D& graph);
// Atomic: temporary file, then rename. Throws IoError.
void writeG2o(const std::string& path, const PoseGraph2D& graph);
void writeG2o(const std::string& path, const PoseGraph3D& graph);

}  // namespace strata
