#include "strata/place/triangulation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "strata/core/angles.h"

namespace strata {
namespace {

std::optional<Vector3> linearTriangulation(const std::vector<SE3>& T_cw, const std::vector<Vector3>& rays,
                                           const std::vector<int>& views) {
  // The DLT rows x P3 - P1, y P3 - P2 of each view; the solution is the eigenvector of A^T A (4 x 4) with the
  // smallest eigenvalue, which is A's last right singular vector.
  Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
  for (int v : views) {
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = T_cw[v].rotation().matrix();
    P.col(3) = T_cw[v].translation();
    const Vector3& x = rays[v];
    const Eigen::RowVector4d r1 = x.x() * P.row(2) - P.row(0), r2 = x.y() * P.row(2) - P.row(1);
    AtA += r1.transpose() * r1 + r2.transpose() * r2;
  }
  const Eigen::Vector4d h = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(AtA).eigenvectors().col(0);
  if (std::abs(h.w()) < 1e-12) return std::nullopt;  // at infinity
  return Vector3(h.head<3>() / h.w());
}

// Gauss-Newton on the pixel errors of the given views.
Vector3 refine(Vector3 X, const std::vector<SE3>& T_cw, const std::vector<Vector2>& pixels,
               const std::vector<int>& views, const PinholeCamera& camera) {
  for (int iteration = 0; iteration < 5; ++iteration) {
    Matrix3 H = Matrix3::Zero();
    Vector3 g = Vector3::Zero();
    for (int v : views) {
      const Vector3 p = T_cw[v] * X;
      if (p.z() <= 1e-6) return X;
      const Eigen::Matrix<double, 2, 3> J = camera.projectionJacobian(p) * T_cw[v].rotation().matrix();
      const Vector2 e = camera.project(p) - pixels[v];
      H += J.transpose() * J;
      g += J.transpose() * e;
    }
    const Vector3 step = H.ldlt().solve(-g);
    if (!step.allFinite()) return X;
    X += step;
    if (step.norm() < 1e-9 * (1 + X.norm())) break;
  }
  return X;
}

}  // namespace

std::optional<TriangulatedPoint> triangulatePoint(const std::vector<SE3>& T_world_camera,
                                                  const std::vector<Vector2>& pixels, const PinholeCamera& camera,
                                                  const TriangulationOptions& o) {
  if (T_world_camera.size() != pixels.size() || pixels.size() < 2) return std::nullopt;
  std::vector<SE3> T_cw;
  std::vector<Vector3> rays;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    T_cw.push_back(T_world_camera[i].inverse());
    rays.push_back(camera.ray(pixels[i]));
  }
  // The views a solution explains.
  auto agreeing = [&](const Vector3& X) {
    std::vector<int> agree;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const Vector3 p = T_cw[i] * X;
      if (p.z() < o.min_depth || p.z() > o.max_depth) continue;
      if ((camera.project(p) - pixels[i]).norm() <= o.max_reprojection) agree.push_back(static_cast<int>(i));
    }
    return agree;
  };
  auto solve = [&](const std::vector<int>& views) -> std::optional<Vector3> {
    const auto X = linearTriangulation(T_cw, rays, views);
    if (!X) return std::nullopt;
    return refine(*X, T_cw, pixels, views, camera);
  };
  // Two views without refinement: enough to tell which views agree.
  auto seed = [&](int a, int b) { return linearTriangulation(T_cw, rays, {a, b}); };
  std::vector<int> views(pixels.size());
  for (std::size_t i = 0; i < views.size(); ++i) views[i] = static_cast<int>(i);
  std::optional<Vector3> X = solve(views);
  std::vector<int> agree = X ? agreeing(*X) : std::vector<int>{};
  if (agree.size() < views.size()) {
    // Some view disagrees (a wrong match biases the joint solution): the pair whose point most views explain
    // decides which views are kept.
    for (std::size_t a = 0; a < views.size(); ++a) {
      for (std::size_t b = a + 1; b < views.size(); ++b) {
        const auto Y = seed(static_cast<int>(a), static_cast<int>(b));
        if (!Y) continue;
        std::vector<int> explained = agreeing(*Y);
        if (explained.size() > agree.size()) agree = std::move(explained);
      }
    }
    if (agree.size() < 2) return std::nullopt;
    X = solve(agree);
    if (!X) return std::nullopt;
    agree = agreeing(*X);
  }
  views = agree;
  if (!X || views.size() < 2) return std::nullopt;
  double widest = 0;
  for (std::size_t a = 0; a < views.size(); ++a) {
    const Vector3 ra = (*X - T_world_camera[views[a]].translation()).normalized();
    for (std::size_t b = a + 1; b < views.size(); ++b) {
      const Vector3 rb = (*X - T_world_camera[views[b]].translation()).normalized();
      widest = std::max(widest, std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)));
    }
  }
  TriangulatedPoint t;
  t.parallax_deg = rad2deg(widest);
  if (t.parallax_deg < o.min_parallax_deg) return std::nullopt;
  t.position = *X;
  t.inliers = views;
  return t;
}

}  // namespace strata
