#include "csgen/motion/newton.h"

#include <Eigen/Dense>

#include <cmath>

#include "newton_small.h"
#include "small_matrix.h"

namespace csgen {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// F and J of the equations at q, into F and J (resized; their storage
// reused across iterations). M, V: Matrix/Vector, or the fixed-capacity
// SmallMatrix/SmallVector where every size fits (no heap allocation).
template <class M, class V>
void evaluate(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q, V& F, M& J) {
  const Eigen::Index m = Eigen::Index(eqs.size()), n = Eigen::Index(q.size());
  F.resize(m);
  J.setZero(m, n);
  double stack_row[kMaxUnknowns];
  std::vector<double> heap_row(q.size() > std::size_t(kMaxUnknowns) ? q.size() : 0);
  double* row = heap_row.empty() ? stack_row : heap_row.data();
  for (Eigen::Index i = 0; i < m; ++i) {
    F(i) = eqs[std::size_t(i)].evaluate(q.data());
    std::fill(row, row + n, 0.0);
    eqs[std::size_t(i)].add_gradient(q.data(), row);
    for (Eigen::Index j = 0; j < n; ++j) J(i, j) = row[std::size_t(j)];
  }
}

bool fits_small(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q) {
  return eqs.size() <= std::size_t(kMaxUnknowns) && q.size() <= std::size_t(kMaxUnknowns);
}

double scale_of(const std::vector<double>& q) {
  double s = 1;
  for (double v : q) s = std::max(s, std::fabs(v));
  return s;
}

}  // namespace

namespace {

template <class MatrixT, class VectorT>
NewtonResult project_impl(const std::vector<QuadraticPolynomial>& eqs, std::vector<double> q, int max_iterations,
                          double tolerance) {
  NewtonResult r;
  VectorT F;
  MatrixT J;
  const double tol = tolerance * scale_of(q) * scale_of(q);
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    evaluate(eqs, q, F, J);
    r.residual = eqs.empty() ? 0 : F.cwiseAbs().maxCoeff();
    if (!std::isfinite(r.residual)) break;
    if (r.residual <= tol) {
      r.converged = true;
      break;
    }
    // Minimum-norm step J^T (J J^T)^-1 F (Cholesky of the small m x m
    // Gram matrix; the CF's rows are independent where it matters).
    Eigen::LLT<MatrixT> llt(J * J.transpose());  // (m x m: m <= the capacity too)
    VectorT step = llt.info() == Eigen::Success ? VectorT(J.transpose() * llt.solve(F))
                                               : VectorT(J.completeOrthogonalDecomposition().solve(F));
    // Damp huge steps: they leave the region where the linearisation helps.
    double norm = step.norm(), cap = 0.5 * scale_of(q);
    if (!std::isfinite(norm)) break;
    if (norm > cap) step *= cap / norm;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= step(Eigen::Index(i));
  }
  r.q = std::move(q);
  return r;
}

template <class MatrixT, class VectorT>
NewtonResult solve_square_impl(const std::vector<QuadraticPolynomial>& eqs, std::vector<double> q, int max_iterations,
                               double tolerance) {
  NewtonResult r;
  if (eqs.size() != q.size()) {
    r.q = std::move(q);
    return r;
  }
  VectorT F;
  MatrixT J;
  const double tol = tolerance * scale_of(q) * scale_of(q);
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    evaluate(eqs, q, F, J);
    r.residual = F.cwiseAbs().maxCoeff();
    if (!std::isfinite(r.residual)) break;
    Eigen::PartialPivLU<MatrixT> lu(J);
    if (!std::isfinite(lu.determinant()) || lu.determinant() == 0) break;
    VectorT step = lu.solve(F);
    if (!step.allFinite()) break;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= step(Eigen::Index(i));
    if (r.residual <= tol && step.cwiseAbs().maxCoeff() <= 1e-15 * scale_of(q)) {
      r.converged = true;
      break;
    }
  }
  if (!r.converged && std::isfinite(r.residual)) {
    evaluate(eqs, q, F, J);
    r.residual = F.cwiseAbs().maxCoeff();
    r.converged = r.residual <= tol;
  }
  r.q = std::move(q);
  return r;
}

}  // namespace

NewtonResult project_onto(const std::vector<QuadraticPolynomial>& eqs, std::vector<double> q, int max_iterations,
                          double tolerance) {
  if (fits_small(eqs, q)) return project_impl<SmallMatrix, SmallVector>(eqs, std::move(q), max_iterations, tolerance);
  return project_impl<Eigen::MatrixXd, Eigen::VectorXd>(eqs, std::move(q), max_iterations, tolerance);
}

NewtonResult solve_square(const std::vector<QuadraticPolynomial>& eqs, std::vector<double> q, int max_iterations,
                          double tolerance) {
  if (fits_small(eqs, q)) return solve_square_impl<SmallMatrix, SmallVector>(eqs, std::move(q), max_iterations, tolerance);
  return solve_square_impl<Eigen::MatrixXd, Eigen::VectorXd>(eqs, std::move(q), max_iterations, tolerance);
}

namespace {
// The null space of J: the trailing columns of Q in a column-pivoted QR of
// J^T (orthonormal, and much cheaper than an SVD). MatrixT: Matrix, or
// SmallMatrix where the sizes fit (no heap allocation; the same algorithm).
// Q of the QR of J^T and the rank: the basis is Q's columns from rank on.
template <class MatrixT, class VectorT>
Eigen::Index null_space_of(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q, MatrixT& Q) {
  VectorT F;
  MatrixT J;
  evaluate(eqs, q, F, J);
  const MatrixT Jt = J.transpose();
  Eigen::ColPivHouseholderQR<MatrixT> qr(Jt);
  Q = qr.householderQ();
  return qr.rank();
}

template <class MatrixT, class VectorT>
std::vector<std::vector<double>> tangent_basis_impl(const std::vector<QuadraticPolynomial>& eqs,
                                                    const std::vector<double>& q, std::size_t variables) {
  MatrixT Q;
  const Eigen::Index rank = null_space_of<MatrixT, VectorT>(eqs, q, Q);
  std::vector<std::vector<double>> basis(variables);
  for (std::size_t i = 0; i < variables; ++i) {
    basis[i].reserve(variables - std::size_t(rank));
    for (Eigen::Index c = rank; c < Eigen::Index(variables); ++c) basis[i].push_back(Q(Eigen::Index(i), c));
  }
  return basis;
}
}  // namespace

std::size_t tangent_basis_into(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q,
                               std::size_t variables, SmallMatrix& T) {
  require_small(std::max({variables, eqs.size(), q.size()}), "tangent_basis_into");
  const auto n = Eigen::Index(variables);
  if (eqs.empty()) {
    T = SmallMatrix::Identity(n, n);
    return variables;
  }
  SmallMatrix Q;
  const Eigen::Index rank = null_space_of<SmallMatrix, SmallVector>(eqs, q, Q);
  T = Q.block(0, rank, n, n - rank);
  return std::size_t(n - rank);
}

std::vector<std::vector<double>> tangent_basis(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q,
                                               std::size_t variables) {
  if (eqs.empty()) {
    std::vector<std::vector<double>> basis(variables);
    for (std::size_t i = 0; i < variables; ++i) {
      basis[i].assign(variables, 0.0);
      basis[i][i] = 1.0;
    }
    return basis;
  }
  if (fits_small(eqs, q)) return tangent_basis_impl<SmallMatrix, SmallVector>(eqs, q, variables);
  return tangent_basis_impl<Matrix, Vector>(eqs, q, variables);
}

std::vector<int> best_coordinate_slices(const std::vector<std::vector<double>>& basis) {
  if (basis.empty() || basis[0].empty()) return {};
  const Eigen::Index n = Eigen::Index(basis.size()), d = Eigen::Index(basis[0].size());
  // Rows of the basis are coordinates; pick d rows giving a well-conditioned
  // d x d block: column-pivoted QR of the transpose.
  Matrix T(d, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < d; ++c) T(c, i) = basis[std::size_t(i)][std::size_t(c)];
  Eigen::ColPivHouseholderQR<Matrix> qr(T);
  std::vector<int> chosen;
  for (Eigen::Index c = 0; c < d; ++c) chosen.push_back(int(qr.colsPermutation().indices()(c)));
  return chosen;
}

double jacobian_condition(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q, std::size_t variables) {
  Vector F;
  Matrix J;
  evaluate(eqs, q, F, J);
  if (eqs.empty()) return 1;
  (void)variables;
  Eigen::JacobiSVD<Matrix> svd(J);
  const auto& s = svd.singularValues();
  return s(s.size() - 1) / s(0);
}

}  // namespace csgen
