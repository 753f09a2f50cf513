// The usual baseline for object data association: a detection joins the nearest object (squared Mahalanobis
// distance with both covariances) of the same most likely class within the gate, or starts a new object; the
// choice is never revisited (refine() only moves the positions).
#pragma once

#include <memory>

#include "strata/semantics/object_association.h"

namespace strata {
namespace detail {
class ObjectClusters;
}

struct NearestNeighbourOptions {
  double gate_chi2 = 11.34;       // 3 degrees of freedom, 99%
  double candidate_radius = 3.0;  // [m] objects farther are not considered
};

class NearestNeighbourAssociator final : public ObjectAssociator {
 public:
  explicit NearestNeighbourAssociator(int classes, NearestNeighbourOptions options = {});
  ~NearestNeighbourAssociator() override;

  int add(const ObjectDetection& detection) override;
  std::vector<int> refine(const std::vector<ObjectDetection>& detections, bool every_keyframe = false) override;
  int objectOf(int detection) const override;
  std::vector<ObjectBelief> objects() const override;

 private:
  NearestNeighbourOptions options_;
  std::unique_ptr<detail::ObjectClusters> clusters_;
};

}  // namespace strata
