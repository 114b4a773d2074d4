#include "csgen/motion/krawczyk.h"

#include <Eigen/Dense>

#include <cmath>

#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"
#include "small_matrix.h"

namespace csgen {

std::vector<Rational> Box::midpoint() const {
  std::vector<Rational> m;
  for (std::size_t i = 0; i < size(); ++i) m.push_back((lo[i] + hi[i]) / 2);
  return m;
}

Rational Box::max_radius() const {
  Rational r(0);
  for (std::size_t i = 0; i < size(); ++i) r = std::max(r, Rational((hi[i] - lo[i]) / 2));
  return r;
}

bool Box::contains(const std::vector<Rational>& q) const {
  for (std::size_t i = 0; i < size(); ++i)
    if (q[i] < lo[i] || q[i] > hi[i]) return false;
  return true;
}

bool Box::contains_in_interior(const Box& inner) const {
  for (std::size_t i = 0; i < size(); ++i)
    if (!(inner.lo[i] > lo[i] && inner.hi[i] < hi[i])) return false;
  return true;
}

Box Box::around(const std::vector<double>& centre, const std::vector<double>& radius) {
  Box b;
  RoundingGuard guard;  // rounding towards +inf: c + r rounds up, -((-c) + r) rounds down
  for (std::size_t i = 0; i < centre.size(); ++i) {
    double up = centre[i] + radius[i];
    double down = -((-centre[i]) + radius[i]);
    b.lo.push_back(rational_from_double(down));
    b.hi.push_back(rational_from_double(up));
  }
  return b;
}

Box Box::short_around(const std::vector<double>& centre, double radius, std::vector<Rational>* exact_centre) {
  int e = 0;
  const Rational r = one_digit_decimal_at_least(radius, &e);
  const int places = std::max(0, 3 - e);  // grid 10^(e - 3) <= r / 1000
  Box b;
  if (exact_centre) exact_centre->clear();
  for (double v : centre) {
    const Rational c = nearest_decimal(v, places);
    b.lo.push_back(c - r);
    b.hi.push_back(c + r);
    if (exact_centre) exact_centre->push_back(c);
  }
  return b;
}

void KrawczykStats::merge(const KrawczykStats& o) {
  double_tests += o.double_tests;
  double_passes += o.double_passes;
  mpfi_tests += o.mpfi_tests;
  mpfi_passes += o.mpfi_passes;
  escalations += o.escalations;
}

KrawczykStats& krawczyk_stats() {
  thread_local KrawczykStats s;
  return s;
}

namespace {

// K(X) for one number type; `inside(k, i)` tests K_i strictly inside X_i.
template <class NT, class Coef, class Inside, class Width>
KrawczykResult krawczyk_core(const SquareSystem& sys, const std::vector<NT>& X, const std::vector<NT>& xt,
                             const std::vector<NT>& Y, Coef&& coef, Inside&& inside, Width&& width) {
  const std::size_t n = sys.size();
  std::vector<NT> Fx(n), J(n * n, NT(0)), d(n);
  for (std::size_t i = 0; i < n; ++i) {
    Fx[i] = sys.rows[i].evaluate(xt.data(), coef);
    sys.rows[i].add_gradient(X.data(), coef, &J[i * n]);
    d[i] = X[i] - xt[i];
  }
  KrawczykResult r;
  for (std::size_t i = 0; i < n; ++i) {
    NT k = xt[i];
    for (std::size_t j = 0; j < n; ++j) k -= Y[i * n + j] * Fx[j];
    for (std::size_t j = 0; j < n; ++j) {
      NT m(i == j ? 1 : 0);
      for (std::size_t l = 0; l < n; ++l) m -= Y[i * n + l] * J[l * n + j];
      k += m * d[j];
    }
    const double wx = width(X[i]);
    r.contraction = std::max(r.contraction, wx > 0 ? width(k) / wx : INFINITY);
    if (!inside(k, i) && r.failing_component < 0) r.failing_component = static_cast<int>(i);
  }
  r.passed = r.failing_component < 0;
  return r;
}

}  // namespace

KrawczykResult krawczyk_test_double(const SquareSystem& sys, const Box& box, const std::vector<Rational>& centre,
                                    const RationalMatrix& Ym) {
  const std::size_t n = sys.size();
  if (box.size() != n || centre.size() != n || (Ym.doubles.size() != n * n && Ym.a.size() != n * n))
    return KrawczykResult{};  // sizes that do not match the system prove nothing
  RoundingGuard guard;
  std::vector<Interval> X(n), xt(n), Y(n * n);
  std::vector<double> lo_sup(n), hi_inf(n);
  for (std::size_t i = 0; i < n; ++i) {
    Interval lo = to_interval(box.lo[i]), hi = to_interval(box.hi[i]);
    X[i] = Interval(lo.inf(), hi.sup());
    lo_sup[i] = lo.sup();  // K_i.inf() > lo_sup >= lo proves K_i.inf() > lo
    hi_inf[i] = hi.inf();
    xt[i] = to_interval(centre[i]);
  }
  const bool from_doubles = Ym.doubles.size() == n * n;  // (the checked sizes: never read past either)
  for (std::size_t k = 0; k < n * n; ++k) Y[k] = from_doubles ? Interval(Ym.doubles[k]) : to_interval(Ym.a[k]);
  KrawczykResult r = krawczyk_core(
      sys, X, xt, Y, [](const Term& t) { return Interval(t.c_lo, t.c_hi); },
      [&](const Interval& k, std::size_t i) { return k.inf() > lo_sup[i] && k.sup() < hi_inf[i]; },
      [](const Interval& v) { return v.sup() - v.inf(); });
  r.precision_bits = 53;
  ++krawczyk_stats().double_tests;
  if (r.passed) ++krawczyk_stats().double_passes;
  return r;
}

KrawczykResult krawczyk_test_mpfi(const SquareSystem& sys, const Box& box, const std::vector<Rational>& centre,
                                  const RationalMatrix& Ym, int bits) {
  const std::size_t n = sys.size();
  if (box.size() != n || centre.size() != n || (Ym.doubles.size() != n * n && Ym.a.size() != n * n))
    return KrawczykResult{};  // sizes that do not match the system prove nothing
  MpfiPrecisionScope scope(bits);
  std::vector<MpfiInterval> X, xt, Y;
  for (std::size_t i = 0; i < n; ++i) {
    X.emplace_back(box.lo[i], box.hi[i], bits);
    xt.emplace_back(centre[i], bits);
  }
  const bool from_rationals = Ym.a.size() == n * n;  // (the checked sizes: never read past either)
  for (std::size_t k = 0; k < n * n; ++k) Y.emplace_back(from_rationals ? Ym.a[k] : Rational(Ym.doubles[k]), bits);
  KrawczykResult r = krawczyk_core(
      sys, X, xt, Y, [bits](const Term& t) { return MpfiInterval(t.c, bits); },
      [&](const MpfiInterval& k, std::size_t i) { return k.lower_exact() > box.lo[i] && k.upper_exact() < box.hi[i]; },
      [](const MpfiInterval& v) { return v.width(); });
  r.precision_bits = bits;
  ++krawczyk_stats().mpfi_tests;
  if (r.passed) ++krawczyk_stats().mpfi_passes;
  return r;
}

std::vector<double> evaluate(const SquareSystem& sys, const std::vector<double>& q) {
  std::vector<double> f(sys.size());
  for (std::size_t i = 0; i < sys.size(); ++i) f[i] = sys.rows[i].evaluate(q.data());
  return f;
}

std::vector<double> jacobian(const SquareSystem& sys, const std::vector<double>& q) {
  const std::size_t m = sys.size(), n = q.size();
  std::vector<double> J(m * n, 0.0);
  for (std::size_t i = 0; i < m; ++i) sys.rows[i].add_gradient(q.data(), &J[i * n]);
  return J;
}

Box DoubleBox::exact() const {
  Box out;
  for (double v : lo) out.lo.push_back(rational_from_double(v));
  for (double v : hi) out.hi.push_back(rational_from_double(v));
  return out;
}

std::optional<std::vector<double>> float_inverse(const std::vector<double>& J, std::size_t n) {
  for (double v : J)
    if (!std::isfinite(v)) return std::nullopt;  // (pivoting on NaN is undefined)
  require_small(n, "float_inverse");
  // Fixed-capacity storage: this runs once per certified piece try.
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), Eigen::Index(n),
                                                                                                    Eigen::Index(n));
  Eigen::FullPivLU<SmallMatrix> lu(Jm);
  if (!lu.isInvertible() || lu.rcond() < 1e-14) return std::nullopt;
  const SmallMatrix inv = lu.inverse();
  std::vector<double> out(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) out[i * n + j] = inv(Eigen::Index(i), Eigen::Index(j));
  for (double v : out)
    if (!std::isfinite(v)) return std::nullopt;
  return out;
}

std::optional<RationalMatrix> double_preconditioner(const SquareSystem& sys, const std::vector<double>& q) {
  std::optional<std::vector<double>> inv = float_inverse(jacobian(sys, q), sys.size());
  if (!inv) return std::nullopt;
  return RationalMatrix{sys.size(), {}, std::move(*inv)};
}

namespace {

// Gauss-Jordan inverse on interval midpoints at the scope's precision; the
// result only guides (Y need not be exact), so midpoints are taken throughout.
std::optional<std::vector<MpfiInterval>> inverse_mid(std::vector<MpfiInterval> a, std::size_t n, int bits) {
  std::vector<MpfiInterval> inv(n * n, MpfiInterval(Rational(0), bits));
  for (std::size_t i = 0; i < n; ++i) inv[i * n + i] = MpfiInterval(Rational(1), bits);
  auto mid = [bits](const MpfiInterval& v) { return MpfiInterval(v.midpoint_exact(), bits); };
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n; ++r) {
      if (std::fabs(a[r * n + c].midpoint_exact().get_d()) > std::fabs(a[piv * n + c].midpoint_exact().get_d())) piv = r;
    }
    if (sign_of(mid(a[piv * n + c])) == Sign::Zero) return std::nullopt;
    if (piv != c) {
      for (std::size_t j = 0; j < n; ++j) {
        std::swap(a[c * n + j], a[piv * n + j]);
        std::swap(inv[c * n + j], inv[piv * n + j]);
      }
    }
    MpfiInterval p = mid(a[c * n + c]);
    for (std::size_t j = 0; j < n; ++j) {
      a[c * n + j] = mid(a[c * n + j] / p);
      inv[c * n + j] = mid(inv[c * n + j] / p);
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      MpfiInterval f = a[r * n + c];
      if (sign_of(f) == Sign::Zero) continue;
      for (std::size_t j = 0; j < n; ++j) {
        a[r * n + j] = mid(a[r * n + j] - f * a[c * n + j]);
        inv[r * n + j] = mid(inv[r * n + j] - f * inv[c * n + j]);
      }
    }
  }
  return inv;
}

}  // namespace

std::optional<HighPrecisionCentre> refine_centre_mpfi(const SquareSystem& sys, const std::vector<Rational>& start,
                                                      int bits, int iterations) {
  const std::size_t n = sys.size();
  MpfiPrecisionScope scope(bits);
  auto coef = [bits](const Term& t) { return MpfiInterval(t.c, bits); };
  std::vector<Rational> x = start;
  std::optional<std::vector<MpfiInterval>> Y;
  for (int it = 0; it < iterations; ++it) {
    std::vector<MpfiInterval> xv, F(n), J(n * n, MpfiInterval(Rational(0), bits));
    for (const auto& v : x) xv.emplace_back(v, bits);
    for (std::size_t i = 0; i < n; ++i) {
      F[i] = sys.rows[i].evaluate(xv.data(), coef);
      sys.rows[i].add_gradient(xv.data(), coef, &J[i * n]);
    }
    Y = inverse_mid(J, n, bits);
    if (!Y) return std::nullopt;
    Rational largest_step(0), scale(1);
    for (std::size_t i = 0; i < n; ++i) {
      MpfiInterval step(Rational(0), bits);
      for (std::size_t j = 0; j < n; ++j) step += (*Y)[i * n + j] * F[j];
      Rational s = abs(step.midpoint_exact());
      largest_step = std::max(largest_step, s);
      Rational ax = abs(x[i]);
      scale = std::max(scale, ax);
      x[i] = (MpfiInterval(x[i], bits) - step).midpoint_exact();
    }
    Rational tolerance = scale;
    mpq_div_2exp(tolerance.get_mpq_t(), tolerance.get_mpq_t(), static_cast<mp_bitcnt_t>(bits - 8));
    if (largest_step <= tolerance) break;
  }
  HighPrecisionCentre out{x, RationalMatrix{n, {}, {}}, Rational(0)};
  for (const auto& y : *Y) out.Y.a.push_back(y.midpoint_exact());
  std::vector<MpfiInterval> xv;
  for (const auto& v : x) xv.emplace_back(v, bits);
  for (std::size_t i = 0; i < n; ++i) {
    MpfiInterval f = sys.rows[i].evaluate(xv.data(), coef);
    Rational lo = abs(f.lower_exact()), hi = abs(f.upper_exact());
    out.residual_bound = std::max(out.residual_bound, std::max(lo, hi));
  }
  return out;
}

}  // namespace csgen
