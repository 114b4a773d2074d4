#include "krawczyk.h"

#include <algorithm>

#include <cmath>

namespace csgen::proofs {

namespace {
Ival num(const Rational& q) { return Arith<Ival>::from(q); }
Ival hull(const Rational& lo, const Rational& hi) { return Arith<Ival>::hull(lo, hi); }
std::vector<double> to_doubles(const std::vector<Rational>& v) {
  std::vector<double> out;
  for (const auto& x : v) out.push_back(to_double(x));
  return out;
}
}  // namespace

CompiledPoly::CompiledPoly(const Poly& p) {
  for (const Term& t : p.terms()) terms.push_back({num(t.c), to_double(t.c), t.i, t.j});
}

CompiledRow::CompiledRow(const Row& r) : p0(r.p0), p1(r.p1), constant(r.p0 == r.p1) {
  for (const CompiledPoly* p : {&p0, &p1})
    for (const auto& t : p->terms)
      for (int v : {t.i, t.j})
        if (v >= 0) vars.push_back(v);
  std::sort(vars.begin(), vars.end());
  vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
}

std::vector<CompiledRow> compile(const std::vector<Row>& rows) {
  std::vector<CompiledRow> out;
  for (const Row& r : rows) out.emplace_back(r);
  return out;
}

namespace {
// The float Jacobian of (1 - s) p0 + s p1 at x (guides the preconditioner only).
std::vector<double> float_jacobian_blend(const std::vector<CompiledRow>& rows, const std::vector<double>& x, double s) {
  const std::size_t n = x.size();
  std::vector<double> J(rows.size() * n, 0.0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (int side = 0; side < 2; ++side) {
      const double w = side == 0 ? 1 - s : s;
      for (const auto& t : (side == 0 ? rows[r].p0 : rows[r].p1).terms) {
        if (t.i < 0) continue;
        if (t.j < 0) {
          J[r * n + std::size_t(t.i)] += w * t.cd;
        } else {
          J[r * n + std::size_t(t.i)] += w * t.cd * x[std::size_t(t.j)];
          J[r * n + std::size_t(t.j)] += w * t.cd * x[std::size_t(t.i)];
        }
      }
    }
  }
  return J;
}

// In place, with one scratch value: no temporaries in the hot loops.
void eval_into(const CompiledPoly& p, const std::vector<Ival>& x, Ival& out, Ival& m) {
  out = Ival(0);
  Ival u;
  for (const auto& t : p.terms) {
    if (t.i < 0) {
      out += t.c;
    } else if (t.j < 0) {
      Ival::mul(m, t.c, x[std::size_t(t.i)]);
      out += m;
    } else {
      Ival::mul(u, t.c, x[std::size_t(t.i)]);
      Ival::mul(m, u, x[std::size_t(t.j)]);
      out += m;
    }
  }
}
void add_gradient_into(const CompiledPoly& p, const std::vector<Ival>& x, std::vector<Ival>& g, Ival& m) {
  for (const auto& t : p.terms) {
    if (t.i < 0) continue;
    if (t.j < 0) {
      g[std::size_t(t.i)] += t.c;
    } else {
      Ival::mul(m, t.c, x[std::size_t(t.j)]);
      g[std::size_t(t.i)] += m;
      Ival::mul(m, t.c, x[std::size_t(t.i)]);
      g[std::size_t(t.j)] += m;
    }
  }
}
// out = (1 - S) a + S b
std::vector<std::vector<std::size_t>> rows_mentioning(const std::vector<CompiledRow>& rows, std::size_t n) {
  std::vector<std::vector<std::size_t>> out(n);
  for (std::size_t l = 0; l < rows.size(); ++l)
    for (int v : rows[l].vars)
      if (std::size_t(v) < n) out[std::size_t(v)].push_back(l);
  return out;
}

void blend_into(const Ival& one_minus_s, const Ival& s, const Ival& a, const Ival& b, Ival& out, Ival& m) {
  Ival::mul(out, one_minus_s, a);
  Ival::mul(m, s, b);
  out += m;
}
}  // namespace

Ival eval(const Poly& p, const std::vector<Ival>& x) {
  Ival v(0);
  for (const Term& t : p.terms()) {
    Ival m = num(t.c);
    if (t.i >= 0) m *= x[std::size_t(t.i)];
    if (t.j >= 0) m *= x[std::size_t(t.j)];
    v += m;
  }
  return v;
}

void add_gradient(const Poly& p, const std::vector<Ival>& x, std::vector<Ival>& g) {
  for (const Term& t : p.terms()) {
    if (t.i < 0) continue;
    const Ival c = num(t.c);
    if (t.j < 0) {
      g[std::size_t(t.i)] += c;
    } else {
      g[std::size_t(t.i)] += c * x[std::size_t(t.j)];
      g[std::size_t(t.j)] += c * x[std::size_t(t.i)];
    }
  }
}

std::optional<std::vector<double>> float_inverse(std::vector<double> a, std::size_t n) {
  std::vector<double> inv(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) inv[i * n + i] = 1;
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t piv = col;
    for (std::size_t r = col + 1; r < n; ++r)
      if (std::fabs(a[r * n + col]) > std::fabs(a[piv * n + col])) piv = r;
    const double p = a[piv * n + col];
    if (!(std::fabs(p) > 0) || !std::isfinite(p)) return std::nullopt;
    for (std::size_t k = 0; k < n; ++k) {
      std::swap(a[piv * n + k], a[col * n + k]);
      std::swap(inv[piv * n + k], inv[col * n + k]);
    }
    for (std::size_t k = 0; k < n; ++k) {
      a[col * n + k] /= p;
      inv[col * n + k] /= p;
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (r == col) continue;
      const double f = a[r * n + col];
      if (f == 0) continue;
      for (std::size_t k = 0; k < n; ++k) {
        a[r * n + k] -= f * a[col * n + k];
        inv[r * n + k] -= f * inv[col * n + k];
      }
    }
  }
  for (double v : inv)
    if (!std::isfinite(v)) return std::nullopt;
  return inv;
}

std::vector<double> float_jacobian(const std::vector<Poly>& f, const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<double> J(f.size() * n, 0.0);
  for (std::size_t r = 0; r < f.size(); ++r) {
    for (const Term& t : f[r].terms()) {
      if (t.i < 0) continue;
      const double c = to_double(t.c);
      if (t.j < 0) {
        J[r * n + std::size_t(t.i)] += c;
      } else {
        J[r * n + std::size_t(t.i)] += c * x[std::size_t(t.j)];
        J[r * n + std::size_t(t.j)] += c * x[std::size_t(t.i)];
      }
    }
  }
  return J;
}

bool point_krawczyk(const std::vector<Poly>& F, const RBox& X, const std::vector<Rational>& centre) {
  const std::size_t n = X.size();
  if (F.size() != n || centre.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!(X.lo[i] <= centre[i] && centre[i] <= X.hi[i])) return false;
  std::optional<std::vector<double>> Y = float_inverse(float_jacobian(F, to_doubles(centre)), n);
  if (!Y) return false;
  std::vector<Ival> c, box, Fc(n), J(n * n, Ival(0));
  for (std::size_t i = 0; i < n; ++i) {
    c.push_back(num(centre[i]));
    box.push_back(hull(X.lo[i], X.hi[i]));
  }
  for (std::size_t r = 0; r < n; ++r) {
    Fc[r] = eval(F[r], c);
    std::vector<Ival> g(n, Ival(0));
    add_gradient(F[r], box, g);
    for (std::size_t j = 0; j < n; ++j) J[r * n + j] = g[j];
  }
  for (std::size_t i = 0; i < n; ++i) {
    Ival k = c[i];
    for (std::size_t j = 0; j < n; ++j) k -= Ival((*Y)[i * n + j], (*Y)[i * n + j]) * Fc[j];
    for (std::size_t j = 0; j < n; ++j) {
      Ival m(i == j ? 1 : 0);
      for (std::size_t l = 0; l < n; ++l) m -= Ival((*Y)[i * n + l], (*Y)[i * n + l]) * J[l * n + j];
      k += m * (box[j] - c[j]);
    }
    if (!k.strictly_within(X.lo[i], X.hi[i])) return false;
  }
  return true;
}

namespace {
// p(c + sigma t) = alpha + beta sigma + gamma sigma^2 at the point (c, t).
// (Three-operand products only: `*=` copies its left side first, and the
// copies were a sixth of the checker's time.)
void expand_along(const CompiledPoly& p, const std::vector<Ival>& c, const std::vector<Ival>& t, Ival& alpha, Ival& beta,
                  Ival& gamma, Ival& m, Ival& u) {
  alpha = Ival(0);
  beta = Ival(0);
  gamma = Ival(0);
  for (const auto& term : p.terms) {
    if (term.i < 0) {
      alpha += term.c;
    } else if (term.j < 0) {
      const std::size_t i = std::size_t(term.i);
      Ival::mul(m, term.c, c[i]);
      alpha += m;
      Ival::mul(m, term.c, t[i]);
      beta += m;
    } else {
      const std::size_t i = std::size_t(term.i), j = std::size_t(term.j);
      Ival::mul(u, term.c, c[i]);
      Ival::mul(m, u, c[j]);
      alpha += m;
      Ival::mul(m, u, t[j]);  // c_ij c_i t_j
      beta += m;
      Ival::mul(u, term.c, t[i]);
      Ival::mul(m, u, c[j]);  // c_ij t_i c_j
      beta += m;
      Ival::mul(m, u, t[j]);
      gamma += m;
    }
  }
}
}  // namespace

namespace {
// A piece's frame for the parametric test: the preconditioner Y (the
// checker's float inverse of G_q(c, s_mid)), c, t and R as intervals, s_mid,
// sigma = S - s_mid and S; nullopt when G_q is singular there or a radius is
// not positive.
struct TubeFrame {
  std::vector<Ival> Y, c, t, R;
  Ival sm, one_minus_sm, sigma, S, one_minus_S;
};
std::optional<TubeFrame> tube_frame(const std::vector<CompiledRow>& rows, const Tube& tube) {
  const std::size_t n = tube.c.size();
  const Rational sm_q = tube.s_mid();
  std::optional<std::vector<double>> Yd = float_inverse(float_jacobian_blend(rows, to_doubles(tube.c), to_double(sm_q)), n);
  if (!Yd) return std::nullopt;
  TubeFrame f;
  for (double y : *Yd) f.Y.push_back(Ival(y, y));
  for (std::size_t i = 0; i < n; ++i) {
    if (!(tube.r[i] > 0)) return std::nullopt;
    f.c.push_back(num(tube.c[i]));
    f.t.push_back(num(tube.t[i]));
    f.R.push_back(hull(-tube.r[i], tube.r[i]));
  }
  const Ival one(1);
  f.sm = num(sm_q);
  f.one_minus_sm = one - f.sm;
  f.sigma = hull(tube.s_lo - sm_q, tube.s_hi - sm_q);
  f.S = hull(tube.s_lo, tube.s_hi);
  f.one_minus_S = one - f.S;
  return f;
}

// k += row i of (I - Y J) times R; J's column j is zero outside the rows
// that mention variable j (rows_of). `row` and `m` are scratch.
void add_contraction_row(std::size_t i, const std::vector<Ival>& Y, const std::vector<Ival>& J,
                         const std::vector<Ival>& R, const std::vector<std::vector<std::size_t>>& rows_of, Ival& k,
                         Ival& row, Ival& m) {
  const std::size_t n = R.size();
  for (std::size_t j = 0; j < n; ++j) {
    row = Ival(i == j ? 1 : 0);
    for (std::size_t l : rows_of[j]) {
      Ival::mul(m, Y[i * n + l], J[l * n + j]);
      row -= m;
    }
    Ival::mul(m, row, R[j]);
    k += m;
  }
}

// G_q evaluated over the tube's whole box c + sigma t + R (and H(0, s) row
// by row before Y): the form graph files of 2026-12-19 and before were
// made with; kept so that they still verify.
bool parametric_krawczyk_whole_box(const std::vector<Row>& G, const std::vector<CompiledRow>& rows, const Tube& tube,
                                   std::vector<Ival>& image) {
  const std::size_t n = tube.c.size();
  if (G.size() != n || rows.size() != n || tube.t.size() != n || tube.r.size() != n || !(tube.s_lo < tube.s_hi)) return false;
  std::optional<TubeFrame> frame = tube_frame(rows, tube);
  if (!frame) return false;
  const auto& [Y, c, t, R, sm, one_minus_sm, sigma, S, one_minus_S] = *frame;
  Ival m, u, a0, b0, g0, a1, b1, g1, k0, k1, k2, k3;
  // H(0, s) = (1 - s) p0(x~) + s p1(x~), s = s_mid + sigma: a cubic in sigma.
  std::vector<Ival> H0(n);
  for (std::size_t i = 0; i < n; ++i) {
    expand_along(rows[i].p0, c, t, a0, b0, g0, m, u);
    if (rows[i].constant) {  // a quadratic in sigma: a0 + sigma (b0 + sigma g0)
      H0[i] = g0;
      H0[i] *= sigma;
      H0[i] += b0;
      H0[i] *= sigma;
      H0[i] += a0;
      continue;
    }
    expand_along(rows[i].p1, c, t, a1, b1, g1, m, u);
    blend_into(one_minus_sm, sm, a0, a1, k0, m);
    blend_into(one_minus_sm, sm, b0, b1, k1, m);
    k1 -= a0;
    k1 += a1;
    blend_into(one_minus_sm, sm, g0, g1, k2, m);
    k2 -= b0;
    k2 += b1;
    k3 = g1;
    k3 -= g0;
    // Horner: k0 + sigma (k1 + sigma (k2 + sigma k3))
    H0[i] = k3;
    H0[i] *= sigma;
    H0[i] += k2;
    H0[i] *= sigma;
    H0[i] += k1;
    H0[i] *= sigma;
    H0[i] += k0;
  }
  // H_r over the tube: (1 - S) grad p0(X) + S grad p1(X), X = c + sigma t + R.
  std::vector<Ival> X(n), J(n * n, Ival(0)), gr0(n), gr1(n);
  for (std::size_t i = 0; i < n; ++i) {
    X[i] = sigma;
    X[i] *= t[i];
    X[i] += c[i];
    X[i] += R[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      gr0[j] = Ival(0);
      gr1[j] = Ival(0);
    }
    add_gradient_into(rows[i].p0, X, gr0, m);
    if (rows[i].constant) {
      for (std::size_t j = 0; j < n; ++j) J[i * n + j] = gr0[j];
      continue;
    }
    add_gradient_into(rows[i].p1, X, gr1, m);
    for (std::size_t j = 0; j < n; ++j) blend_into(one_minus_S, S, gr0[j], gr1[j], J[i * n + j], m);
  }
  // J's column j is zero outside the rows that mention variable j.
  const std::vector<std::vector<std::size_t>> rows_of = rows_mentioning(rows, n);
  image.clear();
  Ival k, row;
  for (std::size_t i = 0; i < n; ++i) {
    k = Ival(0);
    for (std::size_t j = 0; j < n; ++j) {
      Ival::mul(m, Y[i * n + j], H0[j]);
      k -= m;
    }
    add_contraction_row(i, Y, J, R, rows_of, k, row, m);
    if (!k.strictly_within_radius(tube.r[i])) return false;
    image.push_back(k);
  }
  return true;
}

// Adds the Hessian of p times v to g (the gradient of p's quadratic part at v).
void add_hessian_times(const CompiledPoly& p, const std::vector<Ival>& v, std::vector<Ival>& g, Ival& m) {
  for (const auto& t : p.terms) {
    if (t.j < 0) continue;
    Ival::mul(m, t.c, v[std::size_t(t.j)]);
    g[std::size_t(t.i)] += m;
    Ival::mul(m, t.c, v[std::size_t(t.i)]);
    g[std::size_t(t.j)] += m;
  }
}

// With x = c + sigma t + r, s = s_mid + sigma: H(0, s) = k0 + sigma k1 +
// sigma^2 k2 + sigma^3 k3 per row, and G_q = A0 + sigma (A1 + sigma A2) + B
// exactly, A0 = G_q(c, s_mid), A1 = (1 - s_mid) H0 t + s_mid H1 t + grad p1(c)
// - grad p0(c), A2 = (H1 - H0) t, B = (1 - s) H0 r + s H1 r (Hk the rows'
// Hessians): coefficients at the point (c, t), sigma only through its
// powers, and Y k summed power by power before sigma enters.
bool parametric_krawczyk_expanded(const std::vector<CompiledRow>& rows, const Tube& tube, std::vector<Ival>& image) {
  const std::size_t n = tube.c.size();
  std::optional<TubeFrame> frame = tube_frame(rows, tube);
  if (!frame) return false;
  const auto& [Y, c, t, R, sm, one_minus_sm, sigma, S, one_minus_S] = *frame;
  Ival m, u, a0, b0, g0, a1, b1, g1;
  std::vector<Ival> k(4 * n), J(n * n);
  std::vector<Ival> gr0(n), gr1(n), h0(n), h1(n), r0(n), r1(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CompiledRow& row = rows[i];
    for (std::vector<Ival>* v : {&gr0, &gr1, &h0, &h1, &r0, &r1})
      for (auto& x : *v) x = Ival(0);
    expand_along(row.p0, c, t, a0, b0, g0, m, u);
    add_gradient_into(row.p0, c, gr0, m);
    add_hessian_times(row.p0, t, h0, m);
    add_hessian_times(row.p0, R, r0, m);
    if (row.constant) {  // k = (a0, b0, g0, 0); A1 = H0 t, A2 = 0, B = H0 r
      k[4 * i] = a0;
      k[4 * i + 1] = b0;
      k[4 * i + 2] = g0;
      k[4 * i + 3] = Ival(0);
      for (std::size_t j = 0; j < n; ++j) {
        Ival& e = J[i * n + j];
        Ival::mul(e, sigma, h0[j]);
        e += gr0[j];
        e += r0[j];
      }
      continue;
    }
    expand_along(row.p1, c, t, a1, b1, g1, m, u);
    add_gradient_into(row.p1, c, gr1, m);
    add_hessian_times(row.p1, t, h1, m);
    add_hessian_times(row.p1, R, r1, m);
    blend_into(one_minus_sm, sm, a0, a1, k[4 * i], m);
    Ival& k1 = k[4 * i + 1];
    blend_into(one_minus_sm, sm, b0, b1, k1, m);
    k1 -= a0;
    k1 += a1;
    Ival& k2 = k[4 * i + 2];
    blend_into(one_minus_sm, sm, g0, g1, k2, m);
    k2 -= b0;
    k2 += b1;
    k[4 * i + 3] = g1;
    k[4 * i + 3] -= g0;
    for (std::size_t j = 0; j < n; ++j) {
      // A0 + sigma (A1 + sigma A2) + B
      Ival& e = J[i * n + j];
      e = h1[j];
      e -= h0[j];
      e *= sigma;  // sigma A2
      blend_into(one_minus_sm, sm, h0[j], h1[j], u, m);
      e += u;
      e += gr1[j];
      e -= gr0[j];
      e *= sigma;  // sigma (A1 + sigma A2)
      blend_into(one_minus_sm, sm, gr0[j], gr1[j], u, m);
      e += u;
      blend_into(one_minus_S, S, r0[j], r1[j], u, m);
      e += u;
    }
  }
  const std::vector<std::vector<std::size_t>> rows_of = rows_mentioning(rows, n);
  image.clear();
  Ival e[4], ki, mij;
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& x : e) x = Ival(0);
    for (std::size_t l = 0; l < n; ++l)
      for (std::size_t d = 0; d < 4; ++d) {
        Ival::mul(m, Y[i * n + l], k[4 * l + d]);
        e[d] += m;
      }
    // -(e0 + sigma (e1 + sigma (e2 + sigma e3)))
    ki = e[3];
    for (int d = 2; d >= 0; --d) {
      ki *= sigma;
      ki += e[d];
    }
    ki = -ki;
    add_contraction_row(i, Y, J, R, rows_of, ki, mij, m);
    if (!ki.strictly_within_radius(tube.r[i])) return false;
    image.push_back(ki);
  }
  return true;
}
}  // namespace

bool encloses(const RBox& b, const std::vector<Ival>& v) {
  if (b.size() != v.size()) return false;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!v[i].within(b.lo[i], b.hi[i])) return false;
  return true;
}

ParametricOutcome parametric_krawczyk(const std::vector<Row>& G, const std::vector<CompiledRow>& rows, const Tube& tube,
                                      const RBox* stored_image, std::vector<Ival>& image) {
  const std::size_t n = tube.c.size();
  if (G.size() != n || rows.size() != n || tube.t.size() != n || tube.r.size() != n || !(tube.s_lo < tube.s_hi))
    return ParametricOutcome::Fails;
  // Either form proves the piece; the stored image must hold the K of one
  // that passes (a form's K may be wider than the one the file was made with).
  bool contracted = false;
  if (parametric_krawczyk_expanded(rows, tube, image)) {
    contracted = true;
    if (!stored_image || encloses(*stored_image, image)) return ParametricOutcome::Passes;
  }
  if (parametric_krawczyk_whole_box(G, rows, tube, image)) {
    contracted = true;
    if (!stored_image || encloses(*stored_image, image)) return ParametricOutcome::Passes;
  }
  return contracted ? ParametricOutcome::NotInStoredImage : ParametricOutcome::Fails;
}

std::optional<std::vector<Ival>> velocity_enclosure(const std::vector<Row>& G, const std::vector<CompiledRow>& rows,
                                                    const Tube& tube) {
  return velocity_enclosure(G, rows, tube, tube.s_lo, tube.s_hi);
}

std::optional<std::vector<Ival>> velocity_enclosure(const std::vector<Row>& G, const std::vector<CompiledRow>& rows,
                                                    const Tube& tube, const Rational& s_lo, const Rational& s_hi) {
  if (!(tube.s_lo <= s_lo && s_lo < s_hi && s_hi <= tube.s_hi)) return std::nullopt;
  const RBox box = tube_hull(tube, s_lo, s_hi);
  const std::size_t n = box.size();
  if (G.size() != n || rows.size() != n) return std::nullopt;
  std::vector<Ival> X;
  for (std::size_t i = 0; i < n; ++i) X.push_back(hull(box.lo[i], box.hi[i]));
  std::optional<std::vector<double>> Yd = float_inverse(float_jacobian_blend(rows, to_doubles(tube.c), to_double(tube.s_mid())), n);
  if (!Yd) return std::nullopt;
  const Ival S = hull(s_lo, s_hi), one(1);
  // A contains G_q, b contains -G_s = -(p1 - p0), over the box and S.
  std::vector<Ival> A(n * n, Ival(0)), b(n);
  Ival m, e0, e1;
  const Ival one_minus_S = one - S;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Ival> g0(n, Ival(0)), g1(n, Ival(0));
    add_gradient_into(rows[i].p0, X, g0, m);
    if (rows[i].constant) {  // G_s = p1 - p0 = 0 exactly
      for (std::size_t j = 0; j < n; ++j) A[i * n + j] = g0[j];
      b[i] = Ival(0);
      continue;
    }
    add_gradient_into(rows[i].p1, X, g1, m);
    for (std::size_t j = 0; j < n; ++j) blend_into(one_minus_S, S, g0[j], g1[j], A[i * n + j], m);
    eval_into(rows[i].p0, X, e0, m);
    eval_into(rows[i].p1, X, e1, m);
    b[i] = e0;
    b[i] -= e1;
  }
  // Every solution x of A x = b satisfies x = Y b + (I - Y A) x; with
  // rho = ||I - Y A||_inf < 1, |x|_inf <= ||Y b||_inf / (1 - rho) = beta.
  std::vector<Ival> C(n * n), z(n, Ival(0));
  double rho = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Ival row(0);
    for (std::size_t j = 0; j < n; ++j) {
      Ival m(i == j ? 1 : 0);
      for (std::size_t l = 0; l < n; ++l) m -= Ival((*Yd)[i * n + l], (*Yd)[i * n + l]) * A[l * n + j];
      C[i * n + j] = m;
      row += Ival(0.0, m.magnitude());
    }
    for (std::size_t l = 0; l < n; ++l) z[i] += Ival((*Yd)[i * n + l], (*Yd)[i * n + l]) * b[l];
    if (std::isnan(row.upper())) return std::nullopt;  // (std::max would drop it)
    rho = std::max(rho, row.upper());
  }
  if (!(rho < 1)) return std::nullopt;
  double zmax = 0;
  for (const auto& v : z) zmax = std::max(zmax, v.magnitude());
  // beta >= zmax / (1 - rho), rounded up (in MPFI: the one division here).
  const double beta = (MpfiInterval(zmax, zmax, 128) / (MpfiInterval(1) - MpfiInterval(rho, rho, 128))).upper();
  // x in V gives x in z + C V: the first round bounds every component by
  // beta, the next ones by each component's own bound, Gauss-Seidel (a
  // component narrowed is used at once), until no width falls by more than
  // 2^-11 of itself (the generator stops at 2^-10 and after 8 rounds: a
  // narrower enclosure only decides more).
  std::vector<Ival> V(n, Ival(-beta, beta));
  for (int round = 0; round < 16; ++round) {
    bool narrowed = false;
    for (std::size_t i = 0; i < n; ++i) {
      Ival q = z[i];
      for (std::size_t j = 0; j < n; ++j) q += C[i * n + j] * V[j];
      const double width = V[i].upper() - V[i].lower();
      if (!q.intersect(V[i])) return std::nullopt;  // (no solution in V: not for a true path)
      narrowed = narrowed || q.upper() - q.lower() < width - std::ldexp(width, -11);
      V[i] = q;
    }
    if (!narrowed) break;
  }
  return V;
}

RBox tube_at(const Tube& tb, const Rational& s) {
  RBox b;
  const Rational sig = s - tb.s_mid();
  for (std::size_t i = 0; i < tb.c.size(); ++i) {
    const Rational line = tb.c[i] + sig * tb.t[i];
    b.lo.push_back(line - tb.r[i]);
    b.hi.push_back(line + tb.r[i]);
  }
  return b;
}

RBox tube_hull(const Tube& tb) { return tube_hull(tb, tb.s_lo, tb.s_hi); }

RBox tube_hull(const Tube& tb, const Rational& s_a, const Rational& s_b) {
  RBox b;
  const Rational a = s_a - tb.s_mid(), z = s_b - tb.s_mid();
  for (std::size_t i = 0; i < tb.c.size(); ++i) {
    const Rational u = a * tb.t[i], v = z * tb.t[i];
    b.lo.push_back(tb.c[i] + std::min(u, v) - tb.r[i]);
    b.hi.push_back(tb.c[i] + std::max(u, v) + tb.r[i]);
  }
  return b;
}

RBox enclosure_at(const Tube& tb, const RBox& k, const Rational& s) {
  RBox b;
  const Rational sig = s - tb.s_mid();
  for (std::size_t i = 0; i < tb.c.size(); ++i) {
    const Rational line = tb.c[i] + sig * tb.t[i];
    b.lo.push_back(line + k.lo[i]);
    b.hi.push_back(line + k.hi[i]);
  }
  return b;
}

RBox outward_box(const std::vector<Ival>& v) {
  RBox b;
  for (const Ival& x : v) {
    // (A bound beyond the doubles, from a hostile file's huge tube, is
    // taken exactly: a double's infinity has no rational value.)
    const double lo = x.lower(), hi = x.upper();
    b.lo.push_back(std::isfinite(lo) ? Rational(lo) : x.lower_exact());
    b.hi.push_back(std::isfinite(hi) ? Rational(hi) : x.upper_exact());
  }
  return b;
}

bool inside(const RBox& inner, const RBox& outer) {
  if (inner.size() != outer.size()) return false;
  for (std::size_t i = 0; i < inner.size(); ++i)
    if (inner.lo[i] < outer.lo[i] || inner.hi[i] > outer.hi[i]) return false;
  return true;
}

}  // namespace csgen::proofs
