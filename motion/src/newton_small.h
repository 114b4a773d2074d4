#pragma once
// Kernels of newton.cpp on fixed-capacity matrices, for the hot loops that
// keep their matrices on the stack (motion/src only; see small_matrix.h).

#include <cstddef>
#include <vector>

#include "csgen/motion/polynomial.h"
#include "small_matrix.h"

namespace csgen {

// tangent_basis's columns into T (variables x d): d, their number. The same
// numbers as tangent_basis, without its vector per coordinate. Sizes
// within kMaxUnknowns (require_small first).
std::size_t tangent_basis_into(const std::vector<QuadraticPolynomial>& equations, const std::vector<double>& q,
                               std::size_t variables, SmallMatrix& T);

}  // namespace csgen
