#include "object_clusters.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "strata/core/errors.h"

namespace strata {

int mostLikelyClass(const std::vector<double>& p) {
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

int ObjectBelief::label() const { return mostLikelyClass(class_probabilities); }

namespace detail {
namespace {

// The squared Mahalanobis distance of a residual and its Gaussian log-density.
struct Gaussian {
  double mahalanobis2 = 0, log_density = 0;
};

Gaussian gaussian(const Vector3& residual, const Matrix3& covariance) {
  const Eigen::LLT<Matrix3> llt(covariance);
  const double mahalanobis2 = llt.matrixL().solve(residual).squaredNorm();
  const double log_det = 2 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return {mahalanobis2, -0.5 * (mahalanobis2 + log_det + 3 * std::log(2 * M_PI))};
}

}  // namespace

ObjectClusters::ObjectClusters(int classes, double class_prior) : classes_(classes), class_prior_(class_prior) {
  if (classes < 1 || !(class_prior > 0))
    throw InvalidArgument("ObjectClusters: need at least one class and a positive prior");
}

int ObjectClusters::append(const ObjectDetection& detection) {
  detections_.emplace_back();
  detection_information_.emplace_back();
  assignment_.push_back(-1);
  try {
    store(detections() - 1, detection);
  } catch (...) {
    detections_.pop_back();
    detection_information_.pop_back();
    assignment_.pop_back();
    throw;
  }
  return detections() - 1;
}

void ObjectClusters::update(const std::vector<ObjectDetection>& values) {
  if (static_cast<int>(values.size()) != detections()) {
    throw InvalidArgument("object association: " + std::to_string(values.size()) + " detections to update, expected " +
                          std::to_string(detections()));
  }
  const std::vector<int> kept = assignment_;
  objects_.clear();
  for (int i = 0; i < detections(); ++i) {
    assignment_[static_cast<std::size_t>(i)] = -1;
    store(i, values[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < detections(); ++i) assign(i, kept[static_cast<std::size_t>(i)]);
}

void ObjectClusters::store(int i, const ObjectDetection& value) {
  if (static_cast<int>(value.probabilities.size()) != classes_) {
    throw InvalidArgument("object detection: " + std::to_string(value.probabilities.size()) +
                          " class probabilities, expected " + std::to_string(classes_));
  }
  const Eigen::LLT<Matrix3> llt(value.covariance);
  if (llt.info() != Eigen::Success || !value.position.allFinite()) {
    throw InvalidArgument("object detection: position not finite or covariance not positive definite");
  }
  detections_[static_cast<std::size_t>(i)] = value;
  detection_information_[static_cast<std::size_t>(i)] = llt.solve(Matrix3::Identity());
}

int ObjectClusters::assign(int i, int id) {
  if (id < 0) id = next_id_++;
  next_id_ = std::max(next_id_, id + 1);
  Object& o = objects_[id];
  if (o.counts.empty()) o.counts.assign(static_cast<std::size_t>(classes_), 0.0);
  const ObjectDetection& d = detection(i);
  const Matrix3& info = detection_information_[static_cast<std::size_t>(i)];
  o.information += info;
  o.information_position += info * d.position;
  for (int c = 0; c < classes_; ++c)
    o.counts[static_cast<std::size_t>(c)] += d.probabilities[static_cast<std::size_t>(c)];
  o.members.push_back(i);
  o.keyframes.insert(d.keyframe);
  o.stale = true;
  assignment_[static_cast<std::size_t>(i)] = id;
  return id;
}

void ObjectClusters::unassign(int i) {
  const int id = objectOf(i);
  if (id < 0) return;
  Object& o = objects_.at(id);
  if (o.members.size() == 1) {
    objects_.erase(id);
  } else {
    const ObjectDetection& d = detection(i);
    const Matrix3& info = detection_information_[static_cast<std::size_t>(i)];
    o.information -= info;
    o.information_position -= info * d.position;
    for (int c = 0; c < classes_; ++c)
      o.counts[static_cast<std::size_t>(c)] -= d.probabilities[static_cast<std::size_t>(c)];
    o.members.erase(std::find(o.members.begin(), o.members.end(), i));
    o.keyframes.erase(o.keyframes.find(d.keyframe));
    o.stale = true;
  }
  assignment_[static_cast<std::size_t>(i)] = -1;
}

std::vector<int> ObjectClusters::objectIds() const {
  std::vector<int> ids;
  for (const auto& [id, o] : objects_) ids.push_back(id);
  return ids;
}

const ObjectClusters::Object& ObjectClusters::object(int id) const {
  const auto it = objects_.find(id);
  if (it == objects_.end()) throw InvalidArgument("ObjectClusters: no object " + std::to_string(id));
  return it->second;
}

const ObjectClusters::Object& ObjectClusters::fused(int id) const {
  const Object& o = object(id);
  if (o.stale) {
    o.covariance = o.information.inverse();
    o.position = o.covariance * o.information_position;
    o.stale = false;
  }
  return o;
}

int ObjectClusters::size(int id) const { return static_cast<int>(object(id).members.size()); }

bool ObjectClusters::seenIn(int id, int keyframe) const { return object(id).keyframes.count(keyframe) > 0; }

ObjectBelief ObjectClusters::belief(int id) const {
  const Object& o = fused(id);
  ObjectBelief b;
  b.id = id;
  b.covariance = o.covariance;
  b.position = o.position;
  for (std::size_t c = 0; c < static_cast<std::size_t>(classes_); ++c)
    b.class_probabilities.push_back(classProbability(o, c));
  b.detections = o.members;
  return b;
}

double ObjectClusters::classProbability(const Object& o, std::size_t c) const {
  return (class_prior_ + o.counts[c]) / (classes_ * class_prior_ + static_cast<double>(o.members.size()));
}

ObjectClusters::Fit ObjectClusters::fit(int i, int id) const {
  const Object& o = fused(id);
  const ObjectDetection& d = detection(i);
  double agreement = 0;
  for (std::size_t c = 0; c < static_cast<std::size_t>(classes_); ++c)
    agreement += d.probabilities[c] * classProbability(o, c);
  const Gaussian position = gaussian(d.position - o.position, o.covariance + d.covariance);
  return {position.mahalanobis2, position.log_density + std::log(classes_ * agreement)};
}

double ObjectClusters::newObjectLogLikelihood(int i, double new_object_spread) const {
  const ObjectDetection& d = detection(i);
  return gaussian(Vector3::Zero(), d.covariance + new_object_spread * new_object_spread * Matrix3::Identity())
      .log_density;
}

std::vector<int> ObjectClusters::objectsNear(int i, double radius) const {
  std::vector<int> ids;
  const Vector3& p = detection(i).position;
  for (const auto& [id, o] : objects_) {
    if ((fused(id).position - p).squaredNorm() <= radius * radius) ids.push_back(id);
  }
  return ids;
}

}  // namespace detail
}  // namespace strata
