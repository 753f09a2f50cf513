// SE-Sync's certificate of global optimality (Rosen, Carlone, Bandeira and Leonard, IJRR 2019) for poses that
// minimize the sesync objective, sum kappa |R_j - R_i R~|_F^2 + tau |t_j - t_i - R_i t~|^2.
//
// Write the objective as tr(X M X^T) over X = [t_1 .. t_n | R_1 .. R_n] (d x (n + d n)), M sparse and positive
// semidefinite. At a critical point X M = X Lambda, Lambda = blockdiag(0, Lambda_1 .. Lambda_n) with
// Lambda_i = sym(R_i^T (X M)_{R_i}); the poses are a global minimum of the problem and of its semidefinite
// relaxation when C = M - Lambda is positive semidefinite (the translations, unconstrained, need no multiplier:
// C is PSD exactly when SE-Sync's reduced certificate is). The test is a sparse Cholesky factorization of
// C + eta I (CHOLMOD), eta = relative_tolerance times Gershgorin's bound on C's spectrum: it succeeds exactly when
// lambda_min(C) > -eta. That factorization is the whole test.
//
// The eigenvalue reported beside it (optional) says by how much: C has d + 1 null directions at every critical
// point, whatever the answer (the rows of X, and the translations all moved alike), so their eigenvalue 0 says
// nothing; shift-and-invert Lanczos (Spectra) on the rest of the space, at the shift that factored (-eta, or when
// the test fails a shift grown tenfold until C - sigma I factors), finds the smallest eigenvalue there: the margin
// by which a certified solution is certified, or the negative eigenvalue of one that is not.
#pragma once

#include "strata/graph/pose_graph.h"
#include "strata/graph/pose_graph_initialization.h"

namespace strata {

struct CertificateOptions {
  double relative_tolerance = 1e-6;  // of lambda_max, for the smallest eigenvalue's sign
  bool eigenvalue = true;            // also compute min_eigenvalue
  int max_iterations = 20000;        // Lanczos restarts
  double eigen_tolerance = 1e-10;    // Spectra's relative convergence tolerance
};

struct Certificate {
  bool certified = false;
  bool converged = false;      // the eigensolver ran and converged (min_eigenvalue is valid)
  double min_eigenvalue = 0;   // C's smallest eigenvalue off its d + 1 null directions
  double max_eigenvalue = 0;   // Gershgorin's upper bound on |lambda|, the tolerance's scale
  double seconds = 0;          // the test: building C and factoring it
  double eigenvalue_seconds = 0;
};

// Throws InvalidArgument when a pose of the graph has no estimate or an SE-Sync weight is not positive.
template <class PoseT>
Certificate certifySeSync(const PoseGraph<PoseT>& graph, const PoseEstimates<PoseT>& poses,
                          const CertificateOptions& options = {});

}  // namespace strata
