#pragma once
// Segment systems of witness paths (DESIGN.md §5): square systems
// G(q, s) = 0, s in [0, 1], whose rows are affine in s,
//   row(q, s) = (1 - s) p0(q) + s p1(q),
// with p0, p1 quadratic polynomials. A kept equation has p0 = p1; a slice
// whose constant moves has p0 = l - a, p1 = l - b; a slice switching function
// has p0 = f - a, p1 = g - b; a changing PC's progress row has p0 = phi - phi_a,
// p1 = phi - phi_b, so that the change happens exactly at the endpoint.

#include <optional>
#include <string>
#include <vector>

#include "csgen/motion/constraint_system.h"

namespace csgen {

struct PathRow {
  QuadraticPolynomial p0, p1;
  std::string label;
  bool constant_in_s() const { return p0 == p1; }
};

struct PathSegment {
  enum class Kind { Approach, Change, Departure };
  Kind kind = Kind::Approach;
  std::vector<PathRow> rows;
  // The CF whose incidence equations the rows imply for every s in [0, 1]
  // (CF_i for approach and arrival segments, CF_j for a departure).
  ContactFormation holds;
  // The CF that also holds at the changing end: CF_j at s = 1 for an arrival,
  // CF_i at s = 0 for a departure; predicates it forces to zero are certified
  // on the adjacent piece by the mean value form.
  std::optional<ContactFormation> end_cf;
  int end_side = 0;  // +1: the end at s = 1; -1: the end at s = 0
  // An arrival driven by only some of its changes (driving_changes): the CF
  // the rows force at s = 1, from which end_cf follows with strict facts of
  // the end's box (forces_with_strict_facts, checked when the segment is
  // certified; the checker derives it on its own). Not in the graph file.
  std::optional<ContactFormation> end_forced;

  std::size_t size() const { return rows.size(); }
};

std::string to_string(PathSegment::Kind k);  // "approach", "change", "departure"

// Evaluation in double (guides the search only).
std::vector<double> evaluate(const PathSegment& seg, const std::vector<double>& q, double s);
std::vector<double> jacobian_q(const PathSegment& seg, const std::vector<double>& q, double s);  // row major
std::vector<double> derivative_s(const PathSegment& seg, const std::vector<double>& q);          // p1 - p0
// The same into caller-owned buffers of size() and size() * size() doubles
// (no allocation: the hot loops of tracking and certification).
void evaluate_into(const PathSegment& seg, const double* q, double s, double* f);
void jacobian_q_into(const PathSegment& seg, const double* q, double s, double* J);  // row major
void derivative_s_into(const PathSegment& seg, const double* q, double* d);
// The square system G(., s) as polynomials (for Newton and point Krawczyk tests).
SquareSystem at(const PathSegment& seg, const Rational& s);

// Rows of a constraint system held constant along a segment.
std::vector<PathRow> constant_rows(const ConstraintSystem& system);
// A slice row moving (and possibly switching function) from (f = a) to (g = b).
PathRow moving_row(const QuadraticPolynomial& f, const Rational& a, const QuadraticPolynomial& g, const Rational& b,
                   std::string label);

}  // namespace csgen
