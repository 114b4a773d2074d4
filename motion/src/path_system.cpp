#include "csgen/motion/path_system.h"

namespace csgen {

std::string to_string(PathSegment::Kind k) {
  switch (k) {
    case PathSegment::Kind::Approach: return "approach";
    case PathSegment::Kind::Change: return "change";
    case PathSegment::Kind::Departure: return "departure";
  }
  return "?";
}

std::vector<double> evaluate(const PathSegment& seg, const std::vector<double>& q, double s) {
  std::vector<double> f;
  for (const auto& r : seg.rows) f.push_back((1 - s) * r.p0.evaluate(q.data()) + s * r.p1.evaluate(q.data()));
  return f;
}

std::vector<double> jacobian_q(const PathSegment& seg, const std::vector<double>& q, double s) {
  const std::size_t n = q.size();
  std::vector<double> J(seg.rows.size() * n, 0.0), a(n), b(n);
  for (std::size_t i = 0; i < seg.rows.size(); ++i) {
    std::fill(a.begin(), a.end(), 0.0);
    std::fill(b.begin(), b.end(), 0.0);
    seg.rows[i].p0.add_gradient(q.data(), a.data());
    seg.rows[i].p1.add_gradient(q.data(), b.data());
    for (std::size_t j = 0; j < n; ++j) J[i * n + j] = (1 - s) * a[j] + s * b[j];
  }
  return J;
}

std::vector<double> derivative_s(const PathSegment& seg, const std::vector<double>& q) {
  std::vector<double> d;
  for (const auto& r : seg.rows) d.push_back(r.p1.evaluate(q.data()) - r.p0.evaluate(q.data()));
  return d;
}

SquareSystem at(const PathSegment& seg, const Rational& s) {
  SquareSystem sq;
  for (const auto& r : seg.rows) {
    if (r.constant_in_s() || s == 0) sq.rows.push_back(r.p0);
    else if (s == 1) sq.rows.push_back(r.p1);
    else sq.rows.push_back(scale(r.p0, Rational(1) - s) + scale(r.p1, s));
  }
  return sq;
}

std::vector<PathRow> constant_rows(const ConstraintSystem& system) {
  std::vector<PathRow> rows;
  for (const auto& e : system.equations()) rows.push_back({e.poly, e.poly, e.label});
  return rows;
}

PathRow moving_row(const QuadraticPolynomial& f, const Rational& a, const QuadraticPolynomial& g, const Rational& b,
                   std::string label) {
  QuadraticPolynomial p0 = f, p1 = g;
  p0.add_constant(-a);
  p1.add_constant(-b);
  return {std::move(p0), std::move(p1), std::move(label)};
}

}  // namespace csgen
