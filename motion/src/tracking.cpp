#include "csgen/motion/tracking.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>

#include "csgen/motion/box_classification.h"
#include "csgen/motion/newton.h"
#include "newton_small.h"
#include "small_matrix.h"

namespace csgen {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

std::string pc_list(const std::vector<PrincipalContact>& pcs) {
  std::string s;
  for (const auto& pc : pcs) s += (s.empty() ? "" : ", ") + to_string(pc);
  return s;
}

// Newton's corrector on G(., s) from x, in place (the tracker's: at most 8
// steps, converged when a step is below 1e-14 of the scale and the residual
// below 1e-11 of its square); J, F and dx are the caller's buffers.
bool correct_at(const PathSegment& seg, double s, double scale, std::vector<double>& x, SmallRowMatrix& Jrow,
                SmallVector& F, SmallVector& dx) {
  const std::size_t n = x.size();
  for (int it = 0; it < 8; ++it) {
    evaluate_into(seg, x.data(), s, F.data());
    jacobian_q_into(seg, x.data(), s, Jrow.data());
    Eigen::PartialPivLU<SmallMatrix> lu(Jrow);
    if (!(std::fabs(lu.determinant()) > 0)) return false;
    dx = lu.solve(F);
    for (std::size_t i = 0; i < n; ++i) x[i] -= dx(static_cast<Eigen::Index>(i));
    if (dx.cwiseAbs().maxCoeff() <= 1e-14 * scale) return max_abs(evaluate(seg, x, s)) <= 1e-11 * scale * scale;
  }
  return false;
}

}  // namespace

double scene_size(const Scene& scene) {
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300, chain = 0;
  for (const auto& p : scene.polygon.vertices()) {
    lo_x = std::min(lo_x, to_double(p.x));
    hi_x = std::max(hi_x, to_double(p.x));
    lo_y = std::min(lo_y, to_double(p.y));
    hi_y = std::max(hi_y, to_double(p.y));
  }
  for (const auto& l : scene.chain.lengths()) chain += to_double(l);
  return std::max(std::hypot(hi_x - lo_x, hi_y - lo_y), chain);
}

FloatCheck check_configuration(const Scene& scene, const IncidenceStructure& structure, const ContactFormation& expected,
                               const std::vector<double>& q) {
  double scale = 1;
  for (double v : q) scale = std::max(scale, std::fabs(v));
  const Classification c = classify_near_point(scene, structure, q, 1e-10 * scale);
  FloatCheck out;
  out.decided = c.decided;
  if (!c.decided) {
    out.problem = "undecided: " + c.undecided_at;
    return out;
  }
  out.cf = c.cf;
  if (!c.free) {
    out.problem = "not free: " + describe(c.violations[0], scene);
    return out;
  }
  if (c.cf != expected) {
    std::vector<PrincipalContact> extra, missing;
    for (const auto& pc : c.cf)
      if (!expected.contains(pc)) extra.push_back(pc);
    for (const auto& pc : expected)
      if (!c.cf.contains(pc)) missing.push_back(pc);
    out.problem = !extra.empty() ? "unintended contact " + pc_list(extra) : "loss of contact " + pc_list(missing);
    if (!extra.empty() && !missing.empty()) out.problem += ", loss of contact " + pc_list(missing);
    return out;
  }
  out.ok = true;
  return out;
}

TrackResult track_segment(const Scene& scene, const PathSegment& seg, const std::vector<double>& q0) {
  const IncidenceStructure holds(scene, seg.holds);
  std::optional<IncidenceStructure> end;
  if (seg.end_cf) end.emplace(scene, *seg.end_cf);
  return track_segment(scene, seg, q0, holds, end ? &*end : nullptr);
}

TrackResult track_segment(const Scene& scene, const PathSegment& seg, const std::vector<double>& q0,
                          const IncidenceStructure& holds, const IncidenceStructure* end) {
  TrackResult r;
  const std::size_t n = q0.size();
  double scale = 1;
  for (double v : q0) scale = std::max(scale, std::fabs(v));
  std::vector<double> q = q0;
  double s = 0, h = 1.0 / 16;
  r.s.push_back(0);
  r.q.push_back(q);
  // Fixed-capacity buffers, reused by every step (no allocation per step).
  require_small(n, "track_segment");
  const auto N = static_cast<Eigen::Index>(n);
  SmallRowMatrix Jrow(N, N);
  SmallVector F(N), dx(N);
  auto tangent = [&](const std::vector<double>& x, double at) -> std::optional<SmallVector> {
    jacobian_q_into(seg, x.data(), at, Jrow.data());
    derivative_s_into(seg, x.data(), F.data());
    if (!Jrow.allFinite()) return std::nullopt;
    Eigen::FullPivLU<SmallMatrix> lu(Jrow);
    if (!lu.isInvertible()) return std::nullopt;
    const SmallVector b = -F;
    return SmallVector(lu.solve(b));
  };
  while (s < 1) {
    const double s1 = std::min(1.0, s + h);
    std::optional<SmallVector> t = tangent(q, s);
    if (!t) {
      r.stop_reason = "singular segment system at s = " + std::to_string(s);
      r.stop_s = s;
      return r;
    }
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = q[i] + (s1 - s) * (*t)(static_cast<Eigen::Index>(i));
    // Corrector: Newton on G(., s1).
    const bool converged = correct_at(seg, s1, scale, x, Jrow, F, dx);
    double moved = 0;
    for (std::size_t i = 0; i < n; ++i) moved = std::max(moved, std::fabs(x[i] - q[i]));
    if (!converged || moved > 0.05 * scale) {
      h /= 2;
      if (h < 1e-7) {
        r.stop_reason = "tracking stalled at s = " + std::to_string(s);
        r.stop_s = s;
        return r;
      }
      continue;
    }
    // The CF along the way: `holds` inside; at the changing end, the end CF.
    const bool at_changing_end = (seg.end_side > 0 && s1 == 1);
    FloatCheck check = at_changing_end ? check_configuration(scene, *end, *seg.end_cf, x)
                                       : check_configuration(scene, holds, seg.holds, x);
    if (!check.ok) {
      r.stop_reason = check.problem + " at s = " + std::to_string(s1);
      r.stop_s = s1;
      r.stopped_decided = check.decided;
      return r;
    }
    q = x;
    s = s1;
    r.s.push_back(s);
    r.q.push_back(q);
    h = std::min(2 * h, 0.25);
  }
  r.reached = true;
  return r;
}

std::optional<FloatCheck> check_end_near(const Scene& scene, const PathSegment& seg, const std::vector<double>& aim,
                                         const IncidenceStructure& end) {
  if (seg.end_side <= 0 || !seg.end_cf) return std::nullopt;
  const std::size_t n = aim.size();
  require_small(n, "check_end_near");
  const auto N = static_cast<Eigen::Index>(n);
  SmallRowMatrix Jrow(N, N);
  SmallVector F(N), dx(N);
  std::vector<double> x = aim;
  if (!correct_at(seg, 1.0, std::max(1.0, max_abs(aim)), x, Jrow, F, dx)) return std::nullopt;
  return check_configuration(scene, end, *seg.end_cf, x);
}

NumericPath seek_targets(const Scene& scene, const ConstraintSystem& sys, const std::vector<QuadraticPolynomial>& progress,
                         const std::vector<Rational>& targets, const std::vector<double>& q0, double size,
                         const SeekStyle& style, bool check_on_the_way) {
  NumericPath out;
  std::vector<QuadraticPolynomial> eqs;
  for (const auto& e : sys.equations()) eqs.push_back(e.poly);
  for (const auto& f : style.held) {
    QuadraticPolynomial row = f;
    row.add_constant(-rational_from_double(f.evaluate(q0.data())));
    eqs.push_back(std::move(row));
  }
  const std::size_t n = q0.size(), r = progress.size();
  require_small(std::max(n, r), "seek_targets");  // (its step's matrices are fixed-capacity)
  std::vector<double> q = q0, tg;
  for (const auto& t : targets) tg.push_back(to_double(t));
  out.points.push_back(q);
  auto residual = [&](const std::vector<double>& x) {
    std::vector<double> h(r);
    for (std::size_t c = 0; c < r; ++c) h[c] = progress[c].evaluate(x.data()) - tg[c];
    return h;
  };
  const std::vector<double> h0 = residual(q0);
  const double h0_norm = std::max(max_abs(h0), 1e-300);
  const double cap = 0.01 * size;
  // Long way: momentum phase state.
  bool momentum = style.long_way;
  SmallVector last_step;
  // A descent that has stopped descending: the best residual so far and the
  // step it was reached at. Measured on the paper's example (issue 16): the
  // seeks that ran all 250 steps without converging were 2.2 s of 6.7 s of
  // seeking, each wandering about a local minimum of the residual within
  // CF_i for most of its steps. 20 steps without a 1 % fall (at most a
  // fifth of the scene's size walked; was 40): the graphs of scenes/ and of
  // bench/scaling.sh's scenes the same, float-only 3.5 % faster.
  double best = h0_norm;
  int best_step = 0;
  constexpr int kStallSteps = 20;
  // A seek blocked by an obstacle: a step whose end leaves CF_i, and whose
  // half leaves it too, ends the seek. Measured on the paper's example
  // (issue 16): halving on to 2^-9 let 14 000 blocked seeks crawl along the
  // obstacle, 700 000 of the 926 000 projections and checks of all seeks,
  // and 15 of the 3 500 seeks that reached their targets had needed a
  // quarter step or less on the way.
  constexpr int kRefusalsPerStep = 2;
  for (int step = 0; step < 250; ++step) {
    std::vector<double> h = residual(q);
    const double hn = max_abs(h);
    if (hn <= 1e-9 * h0_norm || hn <= 1e-13 * size * size) break;
    if (momentum || hn < 0.99 * best) {  // (the long way's first phase climbs on purpose)
      best = momentum ? std::max(best, hn) : hn;
      best_step = step;
    } else if (step - best_step > kStallSteps) {
      if (hn <= 1e-6 * h0_norm) break;  // (as near as the 250 steps would have had to come)
      out.reason = "the progress stopped falling short of its target";
      return out;
    }
    SmallMatrix Tm;
    const std::size_t d = tangent_basis_into(eqs, q, n, Tm);
    if (d < r) {
      out.reason = "CF_i's manifold has fewer free directions than changes";
      return out;
    }
    SmallMatrix Jh(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(n));
    std::vector<double> row(n);
    for (std::size_t c = 0; c < r; ++c) {
      std::fill(row.begin(), row.end(), 0.0);
      progress[c].add_gradient(q.data(), row.data());
      for (std::size_t i = 0; i < n; ++i) Jh(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(i)) = row[i];
    }
    SmallMatrix A = Jh * Tm;
    SmallVector hv(static_cast<Eigen::Index>(r));
    for (std::size_t c = 0; c < r; ++c) hv(static_cast<Eigen::Index>(c)) = h[c];
    auto cod = A.completeOrthogonalDecomposition();
    SmallVector alpha = -cod.solve(hv);
    SmallVector delta = Tm * alpha;
    if (momentum && last_step.size() > 0 && delta.dot(last_step) > 0) {
      momentum = false;  // descending now continues the motion: descend
    }
    if (momentum) {
      // Against the descent at first, then along the tangent nearest the last step.
      SmallVector dir = last_step.size() == 0 ? SmallVector(-delta) : SmallVector(Tm * (Tm.transpose() * last_step));
      if (dir.norm() == 0) dir = -delta;
      delta = dir * (cap / std::max(dir.norm(), 1e-300));
      if (step > 200) {
        out.reason = "the long way did not come back";
        return out;
      }
    }
    double norm = delta.norm();
    if (!std::isfinite(norm) || norm == 0) {
      out.reason = "the progress cannot be reduced within CF_i (singular)";
      return out;
    }
    if (norm > cap) delta *= cap / norm;
    if (style.amplitude > 0 && d > r) {
      // A tangent direction that leaves the progress unchanged: a null vector of A.
      Eigen::JacobiSVD<SmallMatrix> svd(A, Eigen::ComputeFullV);
      const SmallMatrix& V = svd.matrixV();
      const Eigen::Index free_dirs = static_cast<Eigen::Index>(d) - svd.rank();
      if (free_dirs > 0) {
        Eigen::Index c = svd.rank() + (style.direction % free_dirs);
        SmallVector w = Tm * V.col(c);
        const double progress_done = 1.0 - hn / h0_norm;
        delta += style.amplitude * cap * std::sin(2 * M_PI * style.frequency * progress_done) * w / w.norm();
      }
    }
    // Take the step; when the result leaves CF_i (often an overshoot past the
    // new contact, or a corner cut too short), halve it before giving up.
    bool accepted = false;
    std::string problem;
    int refused = 0;  // steps whose end the check refused
    const int refusals = hn < 0.1 * h0_norm ? 10 : kRefusalsPerStep;
    for (int halving = 0; halving < 10 && !accepted && refused < refusals; ++halving, delta *= 0.5) {
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = q[i] + delta(static_cast<Eigen::Index>(i));
      NewtonResult proj = project_onto(eqs, x);
      if (!proj.converged) {
        problem = "projection onto CF_i failed";
        continue;
      }
      if (check_on_the_way && max_abs(residual(proj.q)) > 1e-6 * h0_norm) {
        FloatCheck check = check_configuration(scene, sys.incidences(), sys.cf(), proj.q);
        if (!check.ok) {
          problem = check.problem;
          ++refused;
          continue;
        }
      }
      SmallVector moved(static_cast<Eigen::Index>(n));
      for (std::size_t i = 0; i < n; ++i) moved(static_cast<Eigen::Index>(i)) = proj.q[i] - q[i];
      last_step = moved;
      q = proj.q;
      accepted = true;
    }
    if (!accepted) {
      out.reason = problem;
      return out;
    }
    out.points.push_back(q);
  }
  if (max_abs(residual(q)) > 1e-6 * h0_norm) {
    out.reason = "the progress did not converge to its target";
    return out;
  }
  out.ok = true;
  return out;
}

std::vector<double> random_walk(const Scene& scene, const ConstraintSystem& sys, const std::vector<double>& q0,
                                double size, int steps, double step, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<QuadraticPolynomial> eqs;
  for (const auto& e : sys.equations()) eqs.push_back(e.poly);
  std::vector<double> q = q0;
  const std::size_t n = q0.size();
  require_small(std::max(n, eqs.size()), "random_walk");
  SmallMatrix T;
  for (int k = 0; k < steps; ++k) {
    const std::size_t d = tangent_basis_into(eqs, q, n, T);
    if (n == 0 || d == 0) break;
    std::vector<double> coef(d);
    double norm = 0;
    for (auto& c : coef) {
      c = g(rng);
      norm += c * c;
    }
    norm = std::sqrt(norm);
    std::vector<double> x = q;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < d; ++c) x[i] += step * size * T(Eigen::Index(i), Eigen::Index(c)) * coef[c] / norm;
    NewtonResult proj = project_onto(eqs, x);
    if (!proj.converged) continue;
    if (check_configuration(scene, sys.incidences(), sys.cf(), proj.q).ok) q = proj.q;
  }
  return q;
}

std::optional<std::vector<std::vector<double>>> compliant_route(const Scene& scene, const ConstraintSystem& sys,
                                                                const std::vector<double>& from,
                                                                const std::vector<double>& to, double size, double step) {
  if (from.size() != to.size()) return std::nullopt;
  std::vector<QuadraticPolynomial> eqs;
  for (const auto& e : sys.equations()) eqs.push_back(e.poly);
  double dist = 0;
  for (std::size_t i = 0; i < from.size(); ++i) dist = std::max(dist, std::fabs(to[i] - from[i]));
  const int count = std::max(2, int(std::ceil(dist / (step * size))));
  std::vector<std::vector<double>> route;
  std::vector<double> last = from;
  for (int k = 1; k <= count; ++k) {
    const double w = double(k) / count;
    std::vector<double> x(from.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = (1 - w) * from[i] + w * to[i];
    NewtonResult proj = project_onto(eqs, x);
    if (!proj.converged) return std::nullopt;
    // No jump to another branch of the manifold between two points.
    double jump = 0;
    for (std::size_t i = 0; i < x.size(); ++i) jump = std::max(jump, std::fabs(proj.q[i] - last[i]));
    if (jump > 3 * std::max(step * size, dist / count)) return std::nullopt;
    if (!check_configuration(scene, sys.incidences(), sys.cf(), proj.q).ok) return std::nullopt;
    route.push_back(proj.q);
    last = proj.q;
  }
  return route;
}

}  // namespace csgen
