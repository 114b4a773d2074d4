#include "csgen/motion/path_system.h"

#include <algorithm>

namespace csgen {

std::string to_string(PathSegment::Kind k) {
  switch (k) {
    case PathSegment::Kind::Approach: return "approach";
    case PathSegment::Kind::Change: return "change";
    case PathSegment::Kind::Departure: return "departure";
  }
  return "?";
}

void evaluate_into(const PathSegment& seg, const double* q, double s, double* f) {
  for (std::size_t i = 0; i < seg.rows.size(); ++i) f[i] = (1 - s) * seg.rows[i].p0.evaluate(q) + s * seg.rows[i].p1.evaluate(q);
}

void jacobian_q_into(const PathSegment& seg, const double* q, double s, double* J) {
  const std::size_t n = seg.rows.size();
  if (n > 64) {  // (never, with the scene caps: the scratch rows below hold 64)
    const std::vector<double> v = jacobian_q(seg, std::vector<double>(q, q + n), s);
    std::copy(v.begin(), v.end(), J);
    return;
  }
  double a[64], b[64];
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(a, a + n, 0.0);
    std::fill(b, b + n, 0.0);
    seg.rows[i].p0.add_gradient(q, a);
    seg.rows[i].p1.add_gradient(q, b);
    for (std::size_t j = 0; j < n; ++j) J[i * n + j] = (1 - s) * a[j] + s * b[j];
  }
}

void derivative_s_into(const PathSegment& seg, const double* q, double* d) {
  for (std::size_t i = 0; i < seg.rows.size(); ++i) d[i] = seg.rows[i].p1.evaluate(q) - seg.rows[i].p0.evaluate(q);
}

std::vector<double> evaluate(const PathSegment& seg, const std::vector<double>& q, double s) {
  std::vector<double> f(seg.rows.size());
  evaluate_into(seg, q.data(), s, f.data());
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
  std::vector<double> d(seg.rows.size());
  derivative_s_into(seg, q.data(), d.data());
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
