// The detections and their objects, with each object's sufficient statistics (information-weighted position,
// class counts, keyframes), kept up to date as detections move between objects. Internal to the associators.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <vector>

#include "strata/semantics/object_association.h"

namespace strata::detail {

class ObjectClusters {
 public:
  ObjectClusters(int classes, double class_prior);

  // Appends a detection, unassigned; returns its index. Throws InvalidArgument on a wrong class count.
  int append(const ObjectDetection& detection);
  // Every detection's position and covariance anew (same order, same count), the assignments kept.
  void update(const std::vector<ObjectDetection>& detections);
  // Assigns an unassigned detection to an object: a new one when object < 0, the object of that id (made again if
  // it has none left) otherwise; returns the object's id.
  int assign(int detection, int object);
  void unassign(int detection);

  int objectOf(int detection) const { return assignment_[static_cast<std::size_t>(detection)]; }
  const ObjectDetection& detection(int i) const { return detections_[static_cast<std::size_t>(i)]; }
  int detections() const { return static_cast<int>(detections_.size()); }
  std::vector<int> objectIds() const;
  // The objects whose fused position is within radius of the detection, by id.
  std::vector<int> objectsNear(int detection, double radius) const;
  bool exists(int object) const { return objects_.count(object) > 0; }
  int size(int object) const;
  // Whether the object already has a detection from this keyframe (other than `except`).
  bool seenIn(int object, int keyframe) const;

  // The object's position (fusion of its detections) and class belief; the object must have detections.
  ObjectBelief belief(int object) const;
  // How the detection fits the object (its other detections): the squared Mahalanobis distance from the object's
  // position with both covariances, and log p(detection | object) up to a constant shared with
  // newObjectLogLikelihood (the Gaussian predictive of the position and the class term log(C sum_c q_c theta_c)).
  struct Fit {
    double mahalanobis2 = 0, log_likelihood = 0;
  };
  Fit fit(int detection, int object) const;
  // The same for an object with no detections yet: the position's density spread new_object_spread around the
  // detection; the class term is 0 (theta uniform).
  double newObjectLogLikelihood(int detection, double new_object_spread) const;
  double mahalanobis2(int detection, int object) const { return fit(detection, object).mahalanobis2; }

 private:
  struct Object {
    Matrix3 information = Matrix3::Zero();
    Vector3 information_position = Vector3::Zero();
    std::vector<double> counts;
    std::vector<int> members;
    std::multiset<int> keyframes;
    // The fused position and its covariance, recomputed when the members change.
    mutable bool stale = true;
    mutable Vector3 position = Vector3::Zero();
    mutable Matrix3 covariance = Matrix3::Identity();
  };
  // The object with its fused position up to date.
  const Object& fused(int id) const;
  const Object& object(int id) const;
  double classProbability(const Object& o, std::size_t c) const;  // the Dirichlet belief's mean
  // The detection's value checked and stored with its information (it must be unassigned).
  void store(int detection, const ObjectDetection& value);

  int classes_;
  double class_prior_;
  std::vector<ObjectDetection> detections_;
  std::vector<Matrix3> detection_information_;
  std::vector<int> assignment_;
  std::map<int, Object> objects_;
  int next_id_ = 0;
};

}  // namespace strata::detail
