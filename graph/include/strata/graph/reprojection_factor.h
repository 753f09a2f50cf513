// A landmark X_w (Point3) seen by the camera of keyframe T_wb (Pose3, body) at pixel z.
//
// Prediction: p_c = T_bc^-1 T_wb^-1 X_w, u = project(p_c) (PinholeCamera). Residual (2): sqrt(weight) (u - z) /
// sigma. The weight scales the observation's information: 1 for a static feature, less for one that may be on
// a moving thing (a semantic weight). The residual cannot be evaluated behind the camera (z < 1 mm): the solver
// then rejects the step.
#pragma once

#include <cmath>
#include <memory>

#include "strata/core/pinhole_camera.h"
#include "strata/core/se3.h"
#include "strata/graph/factor.h"

namespace strata {

class ReprojectionFactor final : public Factor {
 public:
  // Throws InvalidArgument unless sigma > 0 and weight > 0.
  ReprojectionFactor(Key pose, Key landmark, const Vector2& measured, const PinholeCamera& camera,
                     const SE3& T_body_camera, double sigma = 1.0, double weight = 1.0);
  int residualDimension() const override { return 2; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const Vector2& measured() const { return measured_; }
  double weight() const { return weight_; }
  // The same observation with a revised weight (the evidence that the feature is on a moving thing grew), its
  // robust loss kept: what FactorGraph::replace takes. Throws InvalidArgument unless weight > 0.
  std::shared_ptr<ReprojectionFactor> withWeight(double weight) const;
  double sigma() const { return sigma_; }
  // The distance in pixels between prediction and measurement for a squared (whitened) error |r|^2 of this factor.
  double pixels(double squared_error) const { return std::sqrt(squared_error) / scale_; }
  const PinholeCamera& camera() const { return camera_; }
  const SE3& bodyToCamera() const { return T_body_camera_; }

 private:
  void setWeight(double weight);

  Vector2 measured_;
  PinholeCamera camera_;
  Matrix3 R_cb_;
  Vector3 t_cb_;
  SE3 T_body_camera_;
  double weight_;
  double sigma_;
  double scale_;  // sqrt(weight) / sigma
};

}  // namespace strata
