#include "strata/io/g2o.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <istream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>

#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/core/key.h"
#include "strata/graph/information.h"

namespace strata {
namespace {

constexpr std::size_t kWarningLinesShown = 5;

using Fields = std::vector<std::string_view>;

// Splits at whitespace, up to a '#' comment, into views of `line` (no copy per field).
void splitFields(const std::string& line, Fields& fields) {
  fields.clear();
  std::size_t i = 0;
  const std::size_t end = std::min(line.find('#'), line.size());
  while (i < end) {
    while (i < end && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < end && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) fields.emplace_back(line.data() + i, j - i);
    i = j;
  }
}

// A whole field as a double: std::from_chars (exact, and no locale), falling back to strtod for what it does
// not take (a leading '+', hexadecimal, a value out of range: strtod makes that infinite, or 0 if tiny).
bool parseDouble(std::string_view field, double& v) {
  const char* last = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), last, v);
  if (ec == std::errc() && ptr == last) return true;
  const std::string copy(field);
  char* end = nullptr;
  v = std::strtod(copy.c_str(), &end);
  return end != copy.c_str() && *end == '\0';
}

class Parser {
 public:
  Parser(std::string name, const G2oReadOptions& options) : name_(std::move(name)), options_(options) {}

  void parseLine(std::size_t line_number, const std::string& line);
  PoseGraphFile finish();

 private:
  [[noreturn]] void fail(const std::string& message) const { throw ParseError(name_, line_, message); }
  [[noreturn]] void failAt(std::size_t line, const std::string& message) const {
    throw ParseError(name_, line, message);
  }

  // The numbers after the tag: exactly `count`, each finite.
  const std::vector<double>& numbers(const Fields& fields, std::size_t count);
  std::uint64_t poseId(std::string_view field) const;
  // The id of a vertex line; throws when the id already has one.
  std::uint64_t newVertexId(std::string_view field);
  // The two pose ids of an edge line; throws for an edge from a pose to itself.
  std::pair<std::uint64_t, std::uint64_t> edgeEnds(const Fields& f) const;
  void setDimension(int dimension);

  void vertexSE2(const Fields& f);
  void edgeSE2(const Fields& f, bool toro_order);
  void vertexSE3(const Fields& f);
  void edgeSE3(const Fields& f);
  void fix(const Fields& f);
  SO3 rotationFromQuaternion(double qx, double qy, double qz, double qw) const;
  template <class Edge>
  void checkInformation(const Edge& e);
  template <class Graph>
  void checkReferences(const Graph& g) const;

  std::string name_;
  G2oReadOptions options_;
  std::size_t line_ = 0;
  std::string tag_;
  int dimension_ = 0;
  std::size_t dimension_line_ = 0;
  PoseGraph2D graph2_;
  PoseGraph3D graph3_;
  std::vector<double> numbers_;
  Fields fields_;
  std::map<std::uint64_t, std::size_t> vertex_lines_;
  std::vector<std::pair<std::uint64_t, std::size_t>> fix_lines_;
  std::vector<std::size_t> not_positive_definite_;
  std::size_t skipped_ = 0;
};

const std::vector<double>& Parser::numbers(const Fields& fields, std::size_t count) {
  if (fields.size() - 1 != count) {
    fail(tag_ + " needs " + std::to_string(count) + " numbers, found " + std::to_string(fields.size() - 1));
  }
  numbers_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::string_view s = fields[k + 1];
    double v = 0;
    if (!parseDouble(s, v)) {
      fail(tag_ + ": field " + std::to_string(k + 1) + " '" + std::string(s) + "' is not a number");
    }
    if (!std::isfinite(v)) {
      fail(tag_ + ": field " + std::to_string(k + 1) + " '" + std::string(s) + "' is NaN or infinite");
    }
    numbers_[k] = v;
  }
  return numbers_;
}

std::uint64_t Parser::poseId(std::string_view field) const {
  std::uint64_t v = 0;
  const char* last = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), last, v);
  if (field.empty() || ec != std::errc() || ptr != last) {
    fail(tag_ + ": '" + std::string(field) + "' is not a pose id (a non-negative integer)");
  }
  if (v > Key::kMaxIndex) fail(tag_ + ": pose id " + std::string(field) + " exceeds the largest supported id 2^56-1");
  return v;
}

void Parser::setDimension(int dimension) {
  if (dimension_ == 0) {
    dimension_ = dimension;
    dimension_line_ = line_;
  } else if (dimension_ != dimension) {
    fail(tag_ + " is " + std::to_string(dimension) + "-D, but line " + std::to_string(dimension_line_) +
         " made this a " + std::to_string(dimension_) + "-D file");
  }
}

SO3 Parser::rotationFromQuaternion(double qx, double qy, double qz, double qw) const {
  const Quaternion q(qw, qx, qy, qz);
  if (q.norm() < 1e-12) fail(tag_ + ": zero quaternion");
  return SO3::fromQuaternion(q);
}

std::uint64_t Parser::newVertexId(std::string_view field) {
  const std::uint64_t id = poseId(field);
  if (!vertex_lines_.emplace(id, line_).second) {
    fail("pose " + std::to_string(id) + " already defined at line " + std::to_string(vertex_lines_[id]));
  }
  return id;
}

std::pair<std::uint64_t, std::uint64_t> Parser::edgeEnds(const Fields& f) const {
  const std::uint64_t from = poseId(f[1]), to = poseId(f[2]);
  if (from == to) fail(tag_ + " connects pose " + std::to_string(from) + " to itself");
  return {from, to};
}

template <class Edge>
void Parser::checkInformation(const Edge& e) {
  if (!isPositiveDefinite(e.information)) not_positive_definite_.push_back(line_);
}

void Parser::vertexSE2(const Fields& f) {
  setDimension(2);
  const auto& v = numbers(f, 4);
  const std::uint64_t id = newVertexId(f[1]);
  graph2_.poses[id] = Pose2(v[1], v[2], v[3]);
}

void Parser::edgeSE2(const Fields& f, bool toro_order) {
  setDimension(2);
  const auto& v = numbers(f, 11);
  PoseGraph2D::Edge e;
  std::tie(e.from, e.to) = edgeEnds(f);
  e.measurement = Pose2(v[2], v[3], v[4]);
  Matrix3& I = e.information;
  if (toro_order) {  // xx xy yy tt xt yt
    I << v[5], v[6], v[9], v[6], v[7], v[10], v[9], v[10], v[8];
  } else {  // g2o upper triangle: 11 12 13 22 23 33
    I << v[5], v[6], v[7], v[6], v[8], v[9], v[7], v[9], v[10];
  }
  e.line = line_;
  checkInformation(e);
  graph2_.edges.push_back(e);
}

void Parser::vertexSE3(const Fields& f) {
  setDimension(3);
  const auto& v = numbers(f, 8);
  const std::uint64_t id = newVertexId(f[1]);
  graph3_.poses[id] = SE3(rotationFromQuaternion(v[4], v[5], v[6], v[7]), Vector3(v[1], v[2], v[3]));
}

void Parser::edgeSE3(const Fields& f) {
  setDimension(3);
  const auto& v = numbers(f, 30);
  PoseGraph3D::Edge e;
  std::tie(e.from, e.to) = edgeEnds(f);
  e.measurement = SE3(rotationFromQuaternion(v[5], v[6], v[7], v[8]), Vector3(v[2], v[3], v[4]));
  std::size_t k = 9;
  for (int r = 0; r < 6; ++r) {
    for (int c = r; c < 6; ++c) e.information(r, c) = e.information(c, r) = v[k++];
  }
  e.line = line_;
  checkInformation(e);
  graph3_.edges.push_back(e);
}

void Parser::fix(const Fields& f) {
  if (f.size() < 2) fail("FIX needs at least one pose id");
  for (std::size_t k = 1; k < f.size(); ++k) fix_lines_.emplace_back(poseId(f[k]), line_);
}

void Parser::parseLine(std::size_t line_number, const std::string& line) {
  line_ = line_number;
  splitFields(line, fields_);
  const Fields& fields = fields_;
  if (fields.empty()) return;
  tag_ = std::string(fields[0]);
  if (tag_ == "VERTEX_SE2" || tag_ == "VERTEX2") return vertexSE2(fields);
  if (tag_ == "EDGE_SE2") return edgeSE2(fields, false);
  if (tag_ == "EDGE2") return edgeSE2(fields, true);
  if (tag_ == "VERTEX_SE3:QUAT") return vertexSE3(fields);
  if (tag_ == "EDGE_SE3:QUAT") return edgeSE3(fields);
  if (tag_ == "FIX") return fix(fields);
  if (!options_.skip_unknown_tags) fail("unknown tag '" + tag_ + "' (skip unknown tags to ignore it)");
  ++skipped_;
}

template <class Graph>
void Parser::checkReferences(const Graph& g) const {
  const bool has_vertices = !vertex_lines_.empty();
  if (has_vertices) {
    for (const auto& e : g.edges) {
      for (std::uint64_t id : {e.from, e.to}) {
        if (!vertex_lines_.count(id)) {
          failAt(e.line, "edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " refers to pose " +
                             std::to_string(id) + ", which has no vertex line");
        }
      }
    }
  }
  const auto ids = g.poseIds();
  for (const auto& [id, line] : fix_lines_) {
    if (!std::binary_search(ids.begin(), ids.end(), id)) {
      failAt(line, "FIX refers to pose " + std::to_string(id) + ", which does not exist");
    }
  }
}

PoseGraphFile Parser::finish() {
  if (dimension_ == 0) throw ParseError(name_, 0, "no vertices or edges found");
  PoseGraphFile out;
  out.skipped_lines = skipped_;
  auto take = [&](auto& g) {
    checkReferences(g);
    for (const auto& [id, line] : fix_lines_) g.fixed.insert(id);
    out.graph = std::move(g);
  };
  if (dimension_ == 2) take(graph2_);
  else take(graph3_);
  if (!not_positive_definite_.empty()) {
    std::ostringstream os;
    os << name_ << ": " << not_positive_definite_.size()
       << " edges have an information matrix that is not positive definite (lines";
    for (std::size_t k = 0; k < std::min(kWarningLinesShown, not_positive_definite_.size()); ++k) {
      os << ' ' << not_positive_definite_[k];
    }
    if (not_positive_definite_.size() > kWarningLinesShown) os << " ...";
    os << "); chi2 uses the nearest positive-definite matrix, sesync the file's kappa and tau";
    out.warnings.push_back(os.str());
  }
  return out;
}

// The shortest text that reads back as the same double (std::to_chars): lossless like %.17g, several times
// faster to produce, and shorter files.
void writeNumber(std::ostream& out, double v) {
  char buffer[40];
  buffer[0] = ' ';
  const auto result = std::to_chars(buffer + 1, buffer + sizeof buffer, v);
  out.write(buffer, result.ptr - buffer);
}

template <class Matrix>
void writeUpperTriangle(std::ostream& out, const Matrix& I) {
  for (int r = 0; r < I.rows(); ++r) {
    for (int c = r; c < I.cols(); ++c) writeNumber(out, I(r, c));
  }
}

template <class Graph>
void writeFixed(std::ostream& out, const Graph& g) {
  if (g.fixed.empty()) return;
  out << "FIX";
  for (std::uint64_t id : g.fixed) out << ' ' << id;
  out << '\n';
}

void checkStream(const std::ostream& out) {
  if (!out) throw IoError("writing the g2o file failed");
}

}  // namespace

PoseGraphFile parsePoseGraph(std::istream& in, const std::string& name, const G2oReadOptions& options) {
  Parser parser(name, options);
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) parser.parseLine(++line_number, line);
  if (in.bad()) throw IoError(name + ": read error");
  return parser.finish();
}

PoseGraphFile readPoseGraph(const std::string& path, const G2oReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open: " + std::strerror(errno));
  return parsePoseGraph(in, path, options);
}

void writeG2o(std::ostream& out, const PoseGraph2D& g) {
  for (const auto& [id, p] : g.poses) {
    out << "VERTEX_SE2 " << id;
    for (double v : {p.x(), p.y(), p.theta()}) writeNumber(out, v);
    out << '\n';
  }
  writeFixed(out, g);
  for (const auto& e : g.edges) {
    out << "EDGE_SE2 " << e.from << ' ' << e.to;
    for (double v : {e.measurement.x(), e.measurement.y(), e.measurement.theta()}) writeNumber(out, v);
    writeUpperTriangle(out, e.information);
    out << '\n';
  }
  checkStream(out);
}

void writeG2o(std::ostream& out, const PoseGraph3D& g) {
  auto writePose = [&](const SE3& p) {
    const Vector3& t = p.translation();
    const Quaternion& q = p.rotation().quaternion();
    for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) writeNumber(out, v);
  };
  for (const auto& [id, p] : g.poses) {
    out << "VERTEX_SE3:QUAT " << id;
    writePose(p);
    out << '\n';
  }
  writeFixed(out, g);
  for (const auto& e : g.edges) {
    out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to;
    writePose(e.measurement);
    writeUpperTriangle(out, e.information);
    out << '\n';
  }
  checkStream(out);
}

void writeG2o(const std::string& path, const PoseGraph2D& graph) {
  writeFileAtomically(path, [&](std::ostream& out) { writeG2o(out, graph); });
}

void writeG2o(const std::string& path, const PoseGraph3D& graph) {
  writeFileAtomically(path, [&](std::ostream& out) { writeG2o(out, graph); });
}

}  // namespace strata
