#pragma once
// The JSON form of state certificates (it goes into the graph file of
// DESIGN.md §6). Everything a separate checker needs is data: the system's
// polynomials, the slices, the box with exact endpoints, the centre and
// preconditioner, the precision, and how the predicates were decided.
//
//   polynomial term: [coefficient, variable...], e.g. ["-2", "x0", "x1"] is
//   -2 x0 x1, ["1", "y2"] is y2, ["-23.04"] a constant; coefficients exact.

#include <nlohmann/json_fwd.hpp>

#include "csgen/motion/state_certificate.h"

namespace csgen {

nlohmann::json polynomial_to_json(const QuadraticPolynomial& p);
nlohmann::json slice_to_json(const Slice& s);
nlohmann::json state_certificate_to_json(const StateCertificate& cert, const ConstraintSystem& system);

}  // namespace csgen
