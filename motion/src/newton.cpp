#include "csgen/motion/newton.h"

#include <Eigen/Dense>

#include <cmath>

namespace csgen {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

void evaluate(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q, Vector& F, Matrix& J) {
  const Eigen::Index m = Eigen::Index(eqs.size()), n = Eigen::Index(q.size());
  F.resize(m);
  J.setZero(m, n);
  std::vector<double> row(q.size());
  for (Eigen::Index i = 0; i < m; ++i) {
    F(i) = eqs[std::size_t(i)].evaluate(q.data());
    std::fill(row.begin(), row.end(), 0.0);
    eqs[std::size_t(i)].add_gradient(q.data(), row.data());
    for (Eigen::Index j = 0; j < n; ++j) J(i, j) = row[std::size_t(j)];
  }
}

double scale_of(const std::vector<double>& q) {
  double s = 1;
  for (double v : q) s = std::max(s, std::fabs(v));
  return s;
}

}  // namespace

NewtonResult project_onto(const std::vector<QuadraticPolynomial>& eqs, std::vector<double> q, int max_iterations,
                          double tolerance) {
  NewtonResult r;
  Vector F;
  Matrix J;
  const double tol = tolerance * scale_of(q) * scale_of(q);
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    evaluate(eqs, q, F, J);
    r.residual = eqs.empty() ? 0 : F.cwiseAbs().maxCoeff();
    if (!std::isfinite(r.residual)) break;
    if (r.residual <= tol) {
      r.converged = true;
      break;
    }
    Vector step = J.completeOrthogonalDecomposition().solve(F);
    // Damp huge steps: they leave the region where the linearisation helps.
    double norm = step.norm(), cap = 0.5 * scale_of(q);
    if (norm > cap) step *= cap / norm;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= step(Eigen::Index(i));
  }
  r.q = std::move(q);
  return r;
}

NewtonResult solve_square(const std::vector<QuadraticPolynomial>& eqs, std::vector<double> q, int max_iterations,
                          double tolerance) {
  NewtonResult r;
  Vector F;
  Matrix J;
  const double tol = tolerance * scale_of(q) * scale_of(q);
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    evaluate(eqs, q, F, J);
    r.residual = F.cwiseAbs().maxCoeff();
    if (!std::isfinite(r.residual)) break;
    Eigen::FullPivLU<Matrix> lu(J);
    if (!lu.isInvertible()) break;
    Vector step = lu.solve(F);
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

std::vector<std::vector<double>> tangent_basis(const std::vector<QuadraticPolynomial>& eqs, const std::vector<double>& q,
                                               std::size_t variables) {
  Vector F;
  Matrix J;
  evaluate(eqs, q, F, J);
  if (eqs.empty()) J.setZero(0, Eigen::Index(variables));
  Eigen::JacobiSVD<Matrix> svd(J, Eigen::ComputeFullV);
  const Eigen::Index rank = eqs.empty() ? 0 : svd.rank();
  const Matrix& V = svd.matrixV();
  std::vector<std::vector<double>> basis(variables);
  for (std::size_t i = 0; i < variables; ++i) {
    for (Eigen::Index c = rank; c < Eigen::Index(variables); ++c) basis[i].push_back(V(Eigen::Index(i), c));
  }
  return basis;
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
