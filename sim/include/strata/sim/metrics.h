// The field's metrics, with the matching rules documented here and in docs/sim.md.
#pragma once

#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "strata/core/plane3.h"
#include "strata/core/se3.h"
#include "strata/sim/dataset.h"

namespace strata::sim {

struct ErrorStatistics {
  double rmse = 0, mean = 0, median = 0, max = 0;
  std::size_t count = 0;
};

// The rigid transform T (no scale) minimizing sum |reference_i - T estimate_i|^2 (Umeyama 1991).
SE3 umeyamaAlignment(const std::vector<Vector3>& estimate, const std::vector<Vector3>& reference);

// ATE as evo's APE on the translation part: positions aligned by umeyamaAlignment (when align), then
// |p_ref - T p_est|. Throws InvalidArgument when the lengths differ or are zero.
ErrorStatistics absoluteTrajectoryError(const std::vector<SE3>& estimate, const std::vector<SE3>& reference,
                                        bool align = true);

// RPE as evo's RPE on the translation part: E_i = (Q_i^-1 Q_{i+delta})^-1 (P_i^-1 P_{i+delta}), error |trans(E_i)|
// (Q reference, P estimate); no alignment is needed.
ErrorStatistics relativePoseError(const std::vector<SE3>& estimate, const std::vector<SE3>& reference, int delta = 1);

struct MatchScore {
  std::size_t true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision = 0, recall = 0, f1 = 0;
  std::vector<std::pair<int, int>> matches;  // (estimate, truth)
};

// Planes: an estimate matches a truth plane when, with the sign that fits better, the normals are within
// max_angle_deg and the offsets d within max_offset, and their height ranges (when given) overlap by at least half
// the shorter one. Matching is
// one-to-one, greedy by increasing angle/max_angle + |dd|/max_offset.
struct PlaneCandidate {
  Plane3 plane{Vector3::UnitZ(), 0};
  double z_min = -std::numeric_limits<double>::infinity(), z_max = std::numeric_limits<double>::infinity();
};
// With same_facing, normals must point the same way (each face of a wall is its own plane, as in the ground
// truth, so one face's estimate cannot take the other face's place).
MatchScore matchPlanes(const std::vector<PlaneCandidate>& estimates, const std::vector<PlaneCandidate>& truth,
                       double max_angle_deg = 10, double max_offset = 0.2, bool same_facing = false);

// Rooms: an estimate matches a truth room on the same level (|elevation difference| <= 1 m) when the
// intersection over union of their footprints is at least min_iou; one-to-one, greedy by decreasing IoU.
// Footprints may be any simple polygons (an invalid one, crossing itself, overlaps nothing).
struct RoomCandidate {
  std::vector<Vector2> footprint;
  double elevation = 0;
};
MatchScore matchRooms(const std::vector<RoomCandidate>& estimates, const std::vector<RoomCandidate>& truth,
                      double min_iou = 0.5);

// Floors: matched by elevation within tolerance, one-to-one, greedy by increasing difference.
MatchScore matchFloors(const std::vector<double>& estimates, const std::vector<double>& truth, double tolerance = 0.5);

// Polygon area and the area two simple polygons (either orientation) have in common (Boost.Geometry).
double polygonArea(const std::vector<Vector2>& polygon);
double intersectionArea(const std::vector<Vector2>& a, const std::vector<Vector2>& b);
// The area of the polygon shrunk by `inset` on every side (a room's floor inside walls drawn on its centre lines).
double insetArea(const std::vector<Vector2>& polygon, double inset);

// Loop closures: a detected pair (query, match) is correct when it is a true revisit pair (either order), or, when
// `same_place` is given, when same_place(i, j) holds (a re-observation the strict revisit rule leaves out).
// Precision = correct / detected. Recall is over query keyframes: of the keyframes j that have a true revisit
// partner i < j, the fraction for which some correct loop with query j was detected.
struct LoopScore {
  std::size_t detected = 0, correct = 0, queries_with_revisit = 0, queries_found = 0;
  double precision = 0, recall = 0;
};
LoopScore scoreLoops(const std::vector<std::pair<int, int>>& detected, const std::vector<std::pair<int, int>>& truth,
                     const std::function<bool(int, int)>& same_place = {});

// Keyframes whose camera features share at least `min_shared` static landmarks (not on people): they see the same
// place, whatever their distance, heading or time apart. Needs the dataset's ground truth.
std::function<bool(int, int)> seeTheSamePlace(const Dataset& dataset, int min_shared);

// Adjusted Rand index (Hubert and Arabie 1985) between two labelings of the same items. 1 for identical
// partitions (whatever the label names), about 0 for independent ones. Throws when the sizes differ.
double adjustedRandIndex(const std::vector<int>& truth, const std::vector<int>& predicted);

// |found - truth| / truth (0 when both are 0).
double countError(std::size_t found, std::size_t truth);

}  // namespace strata::sim
