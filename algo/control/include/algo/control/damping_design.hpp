#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// Damping for a Cartesian impedance by double diagonalisation (Albu-Schäffer, Ott, Frese,
/// Hirzinger, ICRA 2003): with the task-space inertia Λ = L·Lᵀ (Cholesky) and the eigen-
/// decomposition L⁻¹·K·L⁻ᵀ = V·diag(λ)·Vᵀ, Q = L·V gives Λ = Q·Qᵀ and K = Q·diag(λ)·Qᵀ, so each
/// modal coordinate is a unit mass on a spring λᵢ and D = Q·diag(2ξ√λᵢ)·Qᵀ damps every mode at
/// the ratio ξ. The "2ξ√k" rule is this with Λ = I, which is wrong for a heavy arm (notes §1.3).
/// Where K is zero the design gives no damping: the caller adds a floor.
template <typename Scalar, int Dim>
class DampingDesign {
 public:
  using Matrix = Eigen::Matrix<Scalar, Dim, Dim>;

  /// D for stiffness K (symmetric positive semi-definite) and inertia Λ (symmetric positive
  /// definite), damping ratio ξ >= 0. non_finite_input for NaN/Inf; out_of_range for ξ < 0;
  /// degenerate_input if Λ is not positive definite. Negative eigenvalues of the pencil (a K
  /// that interpolation made slightly indefinite) count as zero, never as NaN.
  static Status design(const Matrix& stiffness, const Matrix& inertia, Scalar damping_ratio,
                       Matrix& damping);
};

template <typename Scalar, int Dim>
Status DampingDesign<Scalar, Dim>::design(const Matrix& stiffness, const Matrix& inertia,
                                          Scalar damping_ratio, Matrix& damping) {
  if (!stiffness.allFinite() || !inertia.allFinite() || !is_finite(damping_ratio)) {
    return Status::non_finite_input;
  }
  if (damping_ratio < Scalar(0)) {
    return Status::out_of_range;
  }
  const Eigen::LLT<Matrix> cholesky(inertia);
  if (cholesky.info() != Eigen::Success) {
    return Status::degenerate_input;
  }
  const Matrix lower = cholesky.matrixL();
  // L⁻¹·K·L⁻ᵀ by two triangular solves, symmetrised against round-off.
  Matrix reduced = cholesky.matrixL().solve(stiffness);
  reduced = cholesky.matrixL().solve(reduced.transpose()).eval();
  reduced = (Scalar(0.5) * (reduced + reduced.transpose())).eval();
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(reduced);
  if (eigen.info() != Eigen::Success) {
    return Status::degenerate_input;
  }
  const Matrix q = lower * eigen.eigenvectors();
  Eigen::Matrix<Scalar, Dim, 1> modal;
  for (int i = 0; i < Dim; ++i) {
    const Scalar lambda = eigen.eigenvalues()(i);
    modal(i) = Scalar(2) * damping_ratio * (lambda > Scalar(0) ? sqrt(lambda) : Scalar(0));
  }
  const Matrix designed = q * modal.asDiagonal() * q.transpose();
  if (!designed.allFinite()) {
    return Status::degenerate_input;
  }
  damping = Scalar(0.5) * (designed + designed.transpose());
  return Status::ok;
}

// On the host these compile once, in algo/control/src/ (float and double), and every other
// translation unit links them: each would otherwise compile the same decompositions again.
// The board builds instantiate them where used (the code the size and tick budgets measure).
#ifdef WIPER_ALGO_CONTROL_INSTANCES
extern template class DampingDesign<float, 6>;
extern template class DampingDesign<double, 6>;
#endif

}  // namespace wiper
