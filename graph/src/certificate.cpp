#include "strata/graph/certificate.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <type_traits>
#include <unordered_map>

#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <Spectra/SymEigsShiftSolver.h>

#include "sparse_cholesky.h"
#include "strata/core/errors.h"
#include "strata/graph/pose_graph_optimizer.h"

namespace strata {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

template <class PoseT>
constexpr int kD = PoseTraits<PoseT>::kDimension;

template <class PoseT>
Eigen::Matrix<double, kD<PoseT>, kD<PoseT>> rotationOf(const PoseT& p) {
  if constexpr (std::is_same_v<PoseT, SE3>) return p.rotation().matrix();
  else return p.rotationMatrix();
}

// Adds v to (r, c) and, off the diagonal, to (c, r).
void addSymmetric(Triplets& t, int r, int c, double v) {
  t.emplace_back(r, c, v);
  if (r != c) t.emplace_back(c, r, v);
}

// (C - sigma I)^-1 through its Cholesky factor, for Spectra's shift-and-invert mode (the factor is made at sigma
// by the caller; set_shift only checks it is the same).
// With `null` (orthonormal columns), the operator is deflated: P (C - sigma I)^-1 P with P the projector onto
// null's orthogonal complement, so Lanczos sees only the eigenvalues of C on that complement.
struct ShiftInvert {
  using Scalar = double;
  const detail::SparseCholesky& factor;
  Eigen::Index n;
  const Eigen::MatrixXd& null;
  Eigen::Index rows() const { return n; }
  Eigen::Index cols() const { return n; }
  void set_shift(double) {}
  void perform_op(const double* x, double* y) const {
    Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x, n);
    v -= null * (null.transpose() * v);
    Eigen::VectorXd w = factor.solve(v);
    w -= null * (null.transpose() * w);
    Eigen::Map<Eigen::VectorXd>(y, n) = w;
  }
};

// An upper bound on C's spectral radius (Gershgorin: the largest absolute row sum).
double spectralBound(const SparseMatrix& C) {
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(C.rows());
  for (int k = 0; k < C.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(C, k); it; ++it) sums[it.row()] += std::abs(it.value());
  }
  return sums.maxCoeff();
}

SparseMatrix shifted(const SparseMatrix& C, double sigma) {
  SparseMatrix I(C.rows(), C.cols());
  I.setIdentity();
  return C - sigma * I;
}

// C's smallest eigenvalue off the columns of `null`, given a sigma below it and the factor of C - sigma I: the
// eigenvalue nearest sigma there. (40 Lanczos vectors: the small eigenvalues of large pose graphs cluster, and
// with 20 kitti_00 took twice the restarts.)
std::optional<double> smallestAbove(const detail::SparseCholesky& factor, Eigen::Index n, double sigma,
                                    const Eigen::MatrixXd& null, const CertificateOptions& options) {
  ShiftInvert op{factor, n, null};
  Spectra::SymEigsShiftSolver<ShiftInvert> eigs(op, 1, std::min<Eigen::Index>(n, 40), sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.eigen_tolerance);
  if (eigs.info() != Spectra::CompInfo::Successful) return std::nullopt;
  return eigs.eigenvalues()[0];
}

}  // namespace

template <class PoseT>
Certificate certifySeSync(const PoseGraph<PoseT>& graph, const PoseEstimates<PoseT>& poses,
                          const CertificateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  constexpr int d = kD<PoseT>;
  const std::vector<std::uint64_t> ids = graph.poseIds();
  const int n = static_cast<int>(ids.size());
  std::unordered_map<std::uint64_t, int> index;
  for (int i = 0; i < n; ++i) {
    if (!poses.count(ids[i])) throw InvalidArgument("certificate: no estimate of pose " + std::to_string(ids[i]));
    index[ids[i]] = i;
  }
  auto tc = [](int i) { return i; };                    // column of t_i
  auto rc = [n](int i, int r) { return n + d * i + r; };  // column r of R_i
  const std::vector<SeSyncWeights> w = edgeWeights(graph, Objective::SeSync);

  // M: each edge adds kappa B B^T (B = E_Rj - E_Ri R~) and tau b b^T (b = e_tj - e_ti - E_Ri t~).
  Triplets t;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const int i = index.at(e.from), j = index.at(e.to);
    const auto Rz = rotationOf(e.measurement);
    const auto tz = e.measurement.translation();
    const double kappa = w[k].kappa, tau = w[k].tau;
    for (int r = 0; r < d; ++r) {
      t.emplace_back(rc(i, r), rc(i, r), kappa);  // R~ R~^T = I
      t.emplace_back(rc(j, r), rc(j, r), kappa);
      for (int c = 0; c < d; ++c) addSymmetric(t, rc(i, r), rc(j, c), -kappa * Rz(r, c));
    }
    t.emplace_back(tc(i), tc(i), tau);
    t.emplace_back(tc(j), tc(j), tau);
    addSymmetric(t, tc(i), tc(j), -tau);
    for (int r = 0; r < d; ++r) {
      addSymmetric(t, tc(j), rc(i, r), -tau * tz[r]);
      addSymmetric(t, tc(i), rc(i, r), tau * tz[r]);
      for (int c = 0; c < d; ++c) t.emplace_back(rc(i, r), rc(i, c), tau * tz[r] * tz[c]);
    }
  }
  const int N = n + d * n;
  SparseMatrix C(N, N);
  C.setFromTriplets(t.begin(), t.end());

  // X^T (N x d), then the multipliers Lambda_i = sym(R_i^T G_i) with G = X M (G_i^T = the R_i rows of M X^T).
  Eigen::MatrixXd Xt = Eigen::MatrixXd::Zero(N, d);
  for (int i = 0; i < n; ++i) {
    const PoseT& p = poses.at(ids[i]);
    Xt.row(tc(i)) = p.translation().transpose();
    Xt.block(rc(i, 0), 0, d, d) = rotationOf(p).transpose();
  }
  const Eigen::MatrixXd MXt = C * Xt;
  Triplets lambda;
  for (int i = 0; i < n; ++i) {
    const Eigen::MatrixXd Ri = Xt.block(rc(i, 0), 0, d, d).transpose();
    const Eigen::MatrixXd Gi = MXt.block(rc(i, 0), 0, d, d).transpose();
    const Eigen::MatrixXd L = 0.5 * (Ri.transpose() * Gi + Gi.transpose() * Ri);
    for (int r = 0; r < d; ++r) {
      for (int c = 0; c < d; ++c) lambda.emplace_back(rc(i, r), rc(i, c), -L(r, c));
    }
  }
  SparseMatrix minus_lambda(N, N);
  minus_lambda.setFromTriplets(lambda.begin(), lambda.end());
  C += minus_lambda;

  // Certified when C + eta I has a Cholesky factorization (C >= -eta I, eta the tolerance on the spectral
  // bound). If not, the shift grows tenfold until C - sigma I factors, for the eigensolver.
  Certificate out;
  const double bound = spectralBound(C);
  out.max_eigenvalue = bound;
  const double eta = options.relative_tolerance * bound;
  double sigma = -eta;
  std::unique_ptr<detail::SparseCholesky> factor = detail::SparseCholesky::tryFactor(shifted(C, sigma));
  out.certified = factor != nullptr;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!options.eigenvalue) return out;
  while (!factor && sigma > -2 * bound) {
    sigma *= 10;
    factor = detail::SparseCholesky::tryFactor(shifted(C, sigma));
  }
  if (factor) {
    // The null directions: the columns of X^T, and ones on the translations.
    Eigen::MatrixXd known(N, d + 1);
    known << Xt, Eigen::VectorXd::Zero(N);
    known.col(d).head(n).setOnes();
    const Eigen::MatrixXd null =
        Eigen::HouseholderQR<Eigen::MatrixXd>(known).householderQ() * Eigen::MatrixXd::Identity(N, d + 1);
    if (const auto smallest = smallestAbove(*factor, N, sigma, null, options)) {
      out.converged = true;
      out.min_eigenvalue = *smallest;
    }
  }
  out.eigenvalue_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - out.seconds;
  return out;
}

template Certificate certifySeSync(const PoseGraph<Pose2>&, const PoseEstimates<Pose2>&, const CertificateOptions&);
template Certificate certifySeSync(const PoseGraph<SE3>&, const PoseEstimates<SE3>&, const CertificateOptions&);

}  // namespace strata
