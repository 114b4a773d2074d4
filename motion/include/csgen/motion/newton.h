#pragma once
// Newton's method in double (Eigen inside; plain vectors in the interface).
// Floating point only guides the search: whatever it finds is certified by
// Krawczyk tests afterwards, or not used.

#include <cstddef>
#include <vector>

#include "csgen/motion/polynomial.h"

namespace csgen {

struct NewtonResult {
  bool converged = false;
  std::vector<double> q;
  double residual = 0;  // max |F_i(q)|
  int iterations = 0;
};

// Gauss-Newton with minimum-norm steps for an under-determined system
// (projection of a guess onto the solution manifold).
NewtonResult project_onto(const std::vector<QuadraticPolynomial>& equations, std::vector<double> q,
                          int max_iterations = 60, double tolerance = 1e-13);

// Newton for a square system.
NewtonResult solve_square(const std::vector<QuadraticPolynomial>& equations, std::vector<double> q,
                          int max_iterations = 40, double tolerance = 1e-14);

// An orthonormal basis of the null space of the equations' Jacobian at q
// (columns, row-major N x d), d = N - rank.
std::vector<std::vector<double>> tangent_basis(const std::vector<QuadraticPolynomial>& equations,
                                               const std::vector<double>& q, std::size_t variables);

// The d coordinates whose slices make the system best conditioned: column
// pivoting on the tangent basis (rows = coordinates).
std::vector<int> best_coordinate_slices(const std::vector<std::vector<double>>& basis);

// Smallest singular value / largest of the Jacobian (conditioning guide).
double jacobian_condition(const std::vector<QuadraticPolynomial>& equations, const std::vector<double>& q,
                          std::size_t variables);

}  // namespace csgen
