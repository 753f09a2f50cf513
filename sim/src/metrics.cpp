#include "strata/sim/metrics.h"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include <Eigen/SVD>

#include "strata/core/angles.h"
#include "strata/core/errors.h"

namespace strata::sim {
namespace {

ErrorStatistics statistics(std::vector<double> errors) {
  ErrorStatistics s;
  s.count = errors.size();
  if (errors.empty()) return s;
  double sum = 0, sum2 = 0;
  for (double e : errors) {
    sum += e;
    sum2 += e * e;
    s.max = std::max(s.max, e);
  }
  s.mean = sum / errors.size();
  s.rmse = std::sqrt(sum2 / errors.size());
  std::sort(errors.begin(), errors.end());
  const std::size_t n = errors.size();
  s.median = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  return s;
}

void finish(MatchScore* s, std::size_t estimates, std::size_t truths) {
  s->true_positives = s->matches.size();
  s->false_positives = estimates - s->true_positives;
  s->false_negatives = truths - s->true_positives;
  s->precision = estimates ? static_cast<double>(s->true_positives) / estimates : (truths ? 0.0 : 1.0);
  s->recall = truths ? static_cast<double>(s->true_positives) / truths : 1.0;
  s->f1 = s->precision + s->recall > 0 ? 2 * s->precision * s->recall / (s->precision + s->recall) : 0.0;
}

// One-to-one greedy matching over (cost, estimate, truth) candidates, lowest cost first.
MatchScore greedy(std::vector<std::tuple<double, int, int>> candidates, std::size_t estimates, std::size_t truths) {
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> used_e(estimates, false), used_t(truths, false);
  MatchScore s;
  for (const auto& [cost, e, t] : candidates) {
    if (used_e[e] || used_t[t]) continue;
    used_e[e] = used_t[t] = true;
    s.matches.emplace_back(e, t);
  }
  std::sort(s.matches.begin(), s.matches.end());
  finish(&s, estimates, truths);
  return s;
}

double choose2(double n) { return n * (n - 1) / 2; }

}  // namespace

SE3 umeyamaAlignment(const std::vector<Vector3>& estimate, const std::vector<Vector3>& reference) {
  if (estimate.size() != reference.size() || estimate.empty()) {
    throw InvalidArgument("alignment needs two trajectories of the same, non-zero length");
  }
  const double n = static_cast<double>(estimate.size());
  Vector3 me = Vector3::Zero(), mr = Vector3::Zero();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    me += estimate[i] / n;
    mr += reference[i] / n;
  }
  Matrix3 sigma = Matrix3::Zero();
  for (std::size_t i = 0; i < estimate.size(); ++i) sigma += (reference[i] - mr) * (estimate[i] - me).transpose() / n;
  Eigen::JacobiSVD<Matrix3> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 S = Matrix3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  const Matrix3 R = svd.matrixU() * S * svd.matrixV().transpose();
  return SE3(SO3::fromMatrix(R), mr - R * me);
}

ErrorStatistics absoluteTrajectoryError(const std::vector<SE3>& estimate, const std::vector<SE3>& reference,
                                        bool align) {
  if (estimate.size() != reference.size() || estimate.empty()) {
    throw InvalidArgument("ATE needs two trajectories of the same, non-zero length");
  }
  std::vector<Vector3> pe, pr;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    pe.push_back(estimate[i].translation());
    pr.push_back(reference[i].translation());
  }
  const SE3 T = align ? umeyamaAlignment(pe, pr) : SE3();
  std::vector<double> errors;
  for (std::size_t i = 0; i < pe.size(); ++i) errors.push_back((pr[i] - T * pe[i]).norm());
  return statistics(errors);
}

ErrorStatistics relativePoseError(const std::vector<SE3>& estimate, const std::vector<SE3>& reference, int delta) {
  if (estimate.size() != reference.size() || delta < 1) throw InvalidArgument("RPE needs equal lengths and delta >= 1");
  std::vector<double> errors;
  for (std::size_t i = 0; i + delta < estimate.size(); ++i) {
    const SE3 q = reference[i].between(reference[i + delta]), p = estimate[i].between(estimate[i + delta]);
    errors.push_back(q.between(p).translation().norm());
  }
  return statistics(errors);
}

MatchScore matchPlanes(const std::vector<PlaneCandidate>& estimates, const std::vector<PlaneCandidate>& truth,
                       double max_angle_deg, double max_offset, bool same_facing) {
  std::vector<std::tuple<double, int, int>> candidates;
  const double max_angle = deg2rad(max_angle_deg);
  for (std::size_t e = 0; e < estimates.size(); ++e) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const PlaneCandidate &a = estimates[e], &b = truth[t];
      // The same height: the ranges overlap by at least half the shorter one (a wall reaching a little into the
      // next floor is not that floor's wall).
      const double overlap = std::min(a.z_max, b.z_max) - std::max(a.z_min, b.z_min);
      if (overlap < 0 || overlap < 0.5 * std::min(a.z_max - a.z_min, b.z_max - b.z_min)) continue;
      const double sign = same_facing || a.plane.normal().dot(b.plane.normal()) >= 0 ? 1.0 : -1.0;
      const double angle = std::acos(std::clamp(sign * a.plane.normal().dot(b.plane.normal()), -1.0, 1.0));
      const double offset = std::abs(sign * a.plane.distance() - b.plane.distance());
      if (angle <= max_angle && offset <= max_offset) {
        candidates.emplace_back(angle / max_angle + offset / max_offset, static_cast<int>(e), static_cast<int>(t));
      }
    }
  }
  return greedy(candidates, estimates.size(), truth.size());
}

double polygonArea(const std::vector<Vector2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vector2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * std::abs(a);
}

namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;  // clockwise, closed: bg::correct() makes it so

// The polygon in Boost.Geometry's form; nothing when it is not a valid simple polygon.
std::optional<BgPolygon> toBoost(const std::vector<Vector2>& corners) {
  BgPolygon p;
  for (const Vector2& c : corners) bg::append(p.outer(), BgPoint(c.x(), c.y()));
  bg::correct(p);
  if (p.outer().size() < 4 || !bg::is_valid(p)) return std::nullopt;
  return p;
}

}  // namespace

double intersectionArea(const std::vector<Vector2>& a, const std::vector<Vector2>& b) {
  const std::optional<BgPolygon> pa = toBoost(a), pb = toBoost(b);
  if (!pa || !pb) return 0.0;
  std::vector<BgPolygon> pieces;
  bg::intersection(*pa, *pb, pieces);
  double area = 0;
  for (const BgPolygon& p : pieces) area += bg::area(p);
  return area;
}

double insetArea(const std::vector<Vector2>& polygon, double inset) {
  const std::optional<BgPolygon> p = toBoost(polygon);
  if (!p) return 0.0;
  bg::model::multi_polygon<BgPolygon> inner;
  bg::buffer(*p, inner, bg::strategy::buffer::distance_symmetric<double>(-inset), bg::strategy::buffer::side_straight(),
             bg::strategy::buffer::join_miter(), bg::strategy::buffer::end_flat(),
             bg::strategy::buffer::point_square());
  return bg::area(inner);
}

MatchScore matchRooms(const std::vector<RoomCandidate>& estimates, const std::vector<RoomCandidate>& truth,
                      double min_iou) {
  std::vector<std::tuple<double, int, int>> candidates;
  for (std::size_t e = 0; e < estimates.size(); ++e) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      if (std::abs(estimates[e].elevation - truth[t].elevation) > 1.0) continue;
      const double inter = intersectionArea(estimates[e].footprint, truth[t].footprint);
      const double uni = polygonArea(estimates[e].footprint) + polygonArea(truth[t].footprint) - inter;
      const double iou = uni > 0 ? inter / uni : 0;
      if (iou >= min_iou) candidates.emplace_back(-iou, static_cast<int>(e), static_cast<int>(t));
    }
  }
  return greedy(candidates, estimates.size(), truth.size());
}

MatchScore matchFloors(const std::vector<double>& estimates, const std::vector<double>& truth, double tolerance) {
  std::vector<std::tuple<double, int, int>> candidates;
  for (std::size_t e = 0; e < estimates.size(); ++e) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const double d = std::abs(estimates[e] - truth[t]);
      if (d <= tolerance) candidates.emplace_back(d, static_cast<int>(e), static_cast<int>(t));
    }
  }
  return greedy(candidates, estimates.size(), truth.size());
}

LoopScore scoreLoops(const std::vector<std::pair<int, int>>& detected, const std::vector<std::pair<int, int>>& truth,
                     const std::function<bool(int, int)>& same_place) {
  auto ordered = [](std::pair<int, int> p) { return p.first < p.second ? p : std::make_pair(p.second, p.first); };
  std::vector<std::pair<int, int>> t;
  for (const auto& p : truth) t.push_back(ordered(p));
  std::sort(t.begin(), t.end());
  std::vector<int> queries;
  for (const auto& p : t) queries.push_back(p.second);
  std::sort(queries.begin(), queries.end());
  queries.erase(std::unique(queries.begin(), queries.end()), queries.end());
  LoopScore s;
  s.detected = detected.size();
  s.queries_with_revisit = queries.size();
  std::vector<int> found;
  for (const auto& d : detected) {
    const auto p = ordered(d);
    if (std::binary_search(t.begin(), t.end(), p) || (same_place && same_place(p.first, p.second))) {
      ++s.correct;
      if (std::binary_search(queries.begin(), queries.end(), p.second)) found.push_back(p.second);
    }
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  s.queries_found = found.size();
  s.precision = s.detected ? static_cast<double>(s.correct) / s.detected : 1.0;
  s.recall = s.queries_with_revisit ? static_cast<double>(s.queries_found) / s.queries_with_revisit : 1.0;
  return s;
}

std::function<bool(int, int)> seeTheSamePlace(const Dataset& d, int min_shared) {
  if (!d.truth) throw InvalidArgument("seeTheSamePlace needs a dataset with ground truth");
  auto seen = std::make_shared<std::vector<std::vector<std::int64_t>>>(d.odometry.size());
  std::map<std::int64_t, bool> on_person;
  for (const GroundTruth::Landmark& l : d.truth->landmarks) on_person[l.id] = l.person >= 0;
  for (const FeatureObservation& f : d.features) {
    const auto it = on_person.find(f.landmark);
    if (f.keyframe < seen->size() && it != on_person.end() && !it->second) (*seen)[f.keyframe].push_back(f.landmark);
  }
  for (auto& s : *seen) std::sort(s.begin(), s.end());
  return [seen, min_shared](int i, int j) {
    if (i < 0 || j < 0 || static_cast<std::size_t>(std::max(i, j)) >= seen->size()) return false;
    const auto& a = (*seen)[i];
    const auto& b = (*seen)[j];
    int common = 0;
    for (std::size_t x = 0, y = 0; x < a.size() && y < b.size();) {
      if (a[x] < b[y]) ++x;
      else if (b[y] < a[x]) ++y;
      else ++common, ++x, ++y;
    }
    return common >= min_shared;
  };
}

double adjustedRandIndex(const std::vector<int>& truth, const std::vector<int>& predicted) {
  if (truth.size() != predicted.size()) throw InvalidArgument("adjusted Rand index needs labelings of the same items");
  const double n = static_cast<double>(truth.size());
  std::map<std::pair<int, int>, double> cells;
  std::map<int, double> rows, cols;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    cells[{truth[i], predicted[i]}] += 1;
    rows[truth[i]] += 1;
    cols[predicted[i]] += 1;
  }
  double index = 0, a = 0, b = 0;
  for (const auto& [k, v] : cells) index += choose2(v);
  for (const auto& [k, v] : rows) a += choose2(v);
  for (const auto& [k, v] : cols) b += choose2(v);
  const double total = choose2(n);
  if (total == 0) return 1.0;
  const double expected = a * b / total, maximum = 0.5 * (a + b);
  if (maximum == expected) return 1.0;  // both partitions trivial (all singletons or one cluster) and equal
  return (index - expected) / (maximum - expected);
}

double countError(std::size_t found, std::size_t truth) {
  if (truth == 0) return found == 0 ? 0.0 : 1.0;
  return std::abs(static_cast<double>(found) - static_cast<double>(truth)) / truth;
}

}  // namespace strata::sim
