// Object data association: which detections are of one object. A detection arrives in the world frame at the
// current pose estimate; an associator assigns it to an object (a new one or one seen before) and may revise its
// assignments later (refine()), when the map's poses have moved and more evidence is in.
//
// Both associators share the object model: an object's position is the fusion of its detections' positions (each
// Gaussian, with the detector's covariance), its class a Dirichlet-categorical belief to which each detection adds
// its class probabilities as fractional counts. Two detections of one keyframe are never one object: a detector
// reports each object once per image.
#pragma once

#include <cstdint>
#include <vector>

#include "strata/core/se3.h"

namespace strata {

// The index of the largest class probability (the first of equals).
int mostLikelyClass(const std::vector<double>& probabilities);

struct ObjectDetection {
  int keyframe = 0;
  Vector3 position = Vector3::Zero();        // world, at the current pose estimate
  Matrix3 covariance = Matrix3::Identity();  // world
  std::vector<double> probabilities;         // over the classes, summing to 1
};

// What is known of one object from its detections.
struct ObjectBelief {
  int id = -1;
  Vector3 position = Vector3::Zero();
  Matrix3 covariance = Matrix3::Identity();
  std::vector<double> class_probabilities;  // the Dirichlet belief's mean
  std::vector<int> detections;              // in the order they were assigned
  int label() const;                        // the most likely class
};

class ObjectAssociator {
 public:
  virtual ~ObjectAssociator() = default;
  // A new detection (its index is the number of detections added before it); returns its object's id. Throws
  // InvalidArgument when the class probabilities do not have the associator's number of classes.
  virtual int add(const ObjectDetection& detection) = 0;
  // The detections' positions and covariances again, at the map's new poses (one per detection added, same
  // order), then any revision of the assignments the associator makes: over the recent keyframes' detections, or
  // over all of them (every_keyframe, after a global optimization). Returns the detections whose object changed.
  // Throws InvalidArgument when the count is wrong.
  virtual std::vector<int> refine(const std::vector<ObjectDetection>& detections, bool every_keyframe = false) = 0;
  // The object a detection is assigned to.
  virtual int objectOf(int detection) const = 0;
  // The objects that have detections, by id.
  virtual std::vector<ObjectBelief> objects() const = 0;
};

}  // namespace strata
