#include "ceres_autodiff_baseline.h"

#include <chrono>
#include <map>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "strata/graph/information.h"

namespace strata::bench {
namespace {

// g2o's SE2 error, templated for automatic differentiation.
struct Se2Error {
  Se2Error(const Pose2& z, const Matrix3& sqrt_info) : z_(z), sqrt_info_(sqrt_info) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const T ca = cos(a[2]), sa = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T lx = ca * dx + sa * dy - T(z_.x()), ly = -sa * dx + ca * dy - T(z_.y());
    const double cz = std::cos(z_.theta()), sz = std::sin(z_.theta());
    T e[3];
    e[0] = cz * lx + sz * ly;
    e[1] = -sz * lx + cz * ly;
    T angle = b[2] - a[2] - T(z_.theta());
    // Normalize to (-pi, pi] the way Ceres' example does.
    const T two_pi = T(2.0 * M_PI);
    e[2] = angle - two_pi * floor((angle + T(M_PI)) / two_pi);
    for (int r = 0; r < 3; ++r)
      residual[r] = sqrt_info_(r, 0) * e[0] + sqrt_info_(r, 1) * e[1] + sqrt_info_(r, 2) * e[2];
    return true;
  }
  Pose2 z_;
  Matrix3 sqrt_info_;
};

// g2o's SE3 error with quaternion parameters [x y z w] and translation [x y z].
struct Se3Error {
  Se3Error(const SE3& z, const Matrix6& sqrt_info) : z_(z), sqrt_info_(sqrt_info) {}
  template <typename T>
  bool operator()(const T* qa, const T* ta, const T* qb, const T* tb, T* residual) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Q> Qa(qa), Qb(qb);
    const Eigen::Map<const V> Ta(ta), Tb(tb);
    const Q qz = z_.rotation().quaternion().template cast<T>();
    const V local = Qa.conjugate() * (Tb - Ta) - z_.translation().template cast<T>();
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = qz.conjugate() * local;
    const Q qe = qz.conjugate() * Qa.conjugate() * Qb;
    const T sign = qe.w() < T(0) ? T(-1) : T(1);
    e.template tail<3>() = sign * qe.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = sqrt_info_.template cast<T>() * e;
    return true;
  }
  SE3 z_;
  Matrix6 sqrt_info_;
};

template <class Info>
Info repaired(const Info& information) {
  return isPositiveDefinite(information) ? information : Info(nearestPositiveDefinite(information));
}

ceres::Solver::Options defaultOptions(int threads) {
  ceres::Solver::Options options;  // Ceres' defaults: LM, radius 1e4, tolerances 1e-6 / 1e-10 / 1e-8
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = 200;
  options.num_threads = threads;
  options.logging_type = ceres::SILENT;
  return options;
}

template <class Clock>
double since(typename Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

BaselineResult solveWithCeresAutodiff(const PoseGraph2D& graph, PoseEstimates<Pose2> initial, int threads) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::map<std::uint64_t, Vector3> x;
  for (const auto& [id, p] : initial) x[id] = p.vector();
  ceres::Problem problem;
  for (const auto& e : graph.edges) {
    const Matrix3 U = sqrtInformation(repaired(e.information));
    auto* cost = new ceres::AutoDiffCostFunction<Se2Error, 3, 3, 3>(new Se2Error(e.measurement, U));
    problem.AddResidualBlock(cost, nullptr, x[e.from].data(), x[e.to].data());
  }
  problem.SetParameterBlockConstant(x[graph.fixed.empty() ? graph.poseIds().front() : *graph.fixed.begin()].data());
  ceres::Solver::Summary summary;
  ceres::Solve(defaultOptions(threads), &problem, &summary);
  return {2 * summary.final_cost, summary.num_successful_steps + summary.num_unsuccessful_steps, since<Clock>(start),
          summary.termination_type == ceres::CONVERGENCE};
}

BaselineResult solveWithCeresAutodiff(const PoseGraph3D& graph, PoseEstimates<SE3> initial, int threads) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::map<std::uint64_t, Eigen::Quaterniond> q;
  std::map<std::uint64_t, Vector3> t;
  for (const auto& [id, p] : initial) {
    q[id] = p.rotation().quaternion();
    t[id] = p.translation();
  }
  ceres::Problem problem;
  ceres::Manifold* quaternion = new ceres::EigenQuaternionManifold;
  for (const auto& e : graph.edges) {
    const Matrix6 U = sqrtInformation(repaired(e.information));
    auto* cost = new ceres::AutoDiffCostFunction<Se3Error, 6, 4, 3, 4, 3>(new Se3Error(e.measurement, U));
    problem.AddResidualBlock(cost, nullptr, q[e.from].coeffs().data(), t[e.from].data(), q[e.to].coeffs().data(),
                             t[e.to].data());
  }
  for (auto& [id, quat] : q) problem.SetManifold(quat.coeffs().data(), quaternion);
  const std::uint64_t anchor = graph.fixed.empty() ? graph.poseIds().front() : *graph.fixed.begin();
  problem.SetParameterBlockConstant(q[anchor].coeffs().data());
  problem.SetParameterBlockConstant(t[anchor].data());
  ceres::Solver::Summary summary;
  ceres::Solve(defaultOptions(threads), &problem, &summary);
  return {2 * summary.final_cost, summary.num_successful_steps + summary.num_unsuccessful_steps, since<Clock>(start),
          summary.termination_type == ceres::CONVERGENCE};
}

}  // namespace strata::bench
