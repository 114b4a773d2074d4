// Candidate paths for the transition search: slices chosen and switched
// along a numeric path, arrival segments (progress rows reaching CF_j's
// equations at s = 1) and departure segments (CF_j's rows, the lost
// constraints moving away at s = 0), and the helpers the variants share.
// Certification is in path_certification.cpp; the variants' order in
// search_variants.cpp.

#include "path_certification.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <stdexcept>

#include "csgen/motion/box_classification.h"
#include "csgen/motion/newton.h"
#include "csgen/motion/tracking.h"
#include "small_matrix.h"

namespace csgen {

namespace transition_detail {

// ---------------------------------------------------------------- helpers

Rational exact(double v) { return rational_from_double(v); }

QuadraticPolynomial coordinate(int v) {
  QuadraticPolynomial p;
  p.add_linear(v, Rational(1));
  return p;
}

std::string var_name(int v) { return std::string(v % 2 == 0 ? "x" : "y") + std::to_string(v / 2); }

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// The float Jacobian of `rows` at q (one row per polynomial).
Eigen::MatrixXd jacobian_at(const std::vector<QuadraticPolynomial>& rows, const std::vector<double>& q) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(q.size()));
  std::vector<double> g(q.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::fill(g.begin(), g.end(), 0.0);
    rows[i].add_gradient(q.data(), g.data());
    for (std::size_t j = 0; j < q.size(); ++j) J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = g[j];
  }
  return J;
}

// Smallest singular value of the square Jacobian of `rows` at q (conditioning guide).
// A cheap estimate of the smallest singular value of a square J: the last
// pivot of a column-pivoted QR (exact up to a modest factor; a guide only).
double smallest_singular(const SmallMatrix& J) {
  const Eigen::ColPivHouseholderQR<SmallMatrix> qr(J);
  const Eigen::Index n = J.rows();
  return std::fabs(qr.matrixR()(n - 1, n - 1));
}

double smallest_singular(const std::vector<QuadraticPolynomial>& rows, const std::vector<double>& q) {
  const std::size_t n = q.size();
  if (rows.size() != n) return 0;
  require_small(n, "smallest_singular");
  return smallest_singular(SmallMatrix(jacobian_at(rows, q)));
}

// The slice rows a path starts with: the state's own slices (box state), or
// coordinate slices at the exact configuration's values (exact state).
struct StartSlices {
  std::vector<int> variables;  // coordinate of each slice row
  std::vector<Rational> values;
};

StartSlices start_slices(const StateAnchor& from, const std::vector<double>& q, const std::vector<QuadraticPolynomial>& extra) {
  StartSlices s;
  if (from.certificate->kind == StateCertificate::Kind::Box) {
    for (const auto& sl : from.certificate->slices) {
      s.variables.push_back(sl.variable);
      s.values.push_back(sl.value);
    }
    return s;
  }
  // Exact state: choose well-conditioned coordinates for [F_i; extra rows].
  std::vector<QuadraticPolynomial> eqs;
  for (const auto& e : from.system->equations()) eqs.push_back(e.poly);
  for (const auto& p : extra) eqs.push_back(p);
  for (int v : best_coordinate_slices(tangent_basis(eqs, q, q.size()))) s.variables.push_back(v);
  std::sort(s.variables.begin(), s.variables.end());
  const auto& vs = from.certificate->exact_vertices;
  for (int v : s.variables) s.values.push_back(v % 2 == 0 ? vs[std::size_t(v / 2)].x : vs[std::size_t(v / 2)].y);
  return s;
}

std::vector<double> start_configuration(const StateAnchor& from) {
  std::vector<double> q;
  if (from.certificate->kind == StateCertificate::Kind::Exact) {
    for (const auto& p : from.certificate->exact_vertices) {
      q.push_back(to_double(p.x));
      q.push_back(to_double(p.y));
    }
  } else {
    for (const auto& c : from.certificate->centre) q.push_back(to_double(c));
  }
  return q;
}

// Picks indices 0 = i_0 < ... < i_K = last of a point list, equally spaced.
std::vector<std::size_t> subsample(std::size_t count, std::size_t segments) {
  std::vector<std::size_t> idx;
  segments = std::max<std::size_t>(1, std::min(segments, count - 1));
  for (std::size_t k = 0; k <= segments; ++k) idx.push_back(k * (count - 1) / segments);
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}

// -------------------------------------------------------------- the search

// A CF_i-compliant route from q_start to a hint (nullopt: it leaves CF_i).
std::optional<std::vector<std::vector<double>>> compliant_route(const SearchContext& ctx, const std::vector<double>& hint) {
  return csgen::compliant_route(ctx.scene, *ctx.from.system, ctx.q_start, hint, ctx.size, 0.01);
}

// Numerically tracks the candidate's segments one after another.
namespace {
// Measured on the paper's example (issue 16): after arrival_end_is_free, a
// quarter of the search's time still went to arrival candidates tracked
// through all their segments (60 and more) only to fail the check at the
// last one's end, s = 1 (not free, another CF, or undecided there). That end
// is where the tracker's corrector lands from the numeric path's end (the
// slices' final values are its coordinates, the progress rows' targets are
// met there): the same check, made there first, fails the candidate with
// the reason the tracker would give. Made after the first segment tracks,
// so that candidates failing at once (most) do not pay for it.
bool end_checks_out(const SearchContext& ctx, const PathCandidate& cand, std::string& reason) {
  if (!ctx.options.check_ends_before_tracking || cand.aimed_end.empty() || cand.segments.size() < 2) return true;
  const PathSegment& last = cand.segments.back();
  if (last.end_side <= 0 || !last.end_cf) return true;
  const std::optional<FloatCheck> check = check_end_near(ctx.scene, last, cand.aimed_end, ctx.incidences(*last.end_cf));
  if (!check || check->ok || !check->decided) return true;  // (undecided: the tracked end, a rounding away, may decide)
  reason = to_string(last.kind) + " segment " + std::to_string(cand.segments.size() - 1) + ": " + check->problem +
           " at s = " + std::to_string(1.0);
  ++transition_stats().variants[variant_family(cand.variant)].failed_before_tracking;
  return false;
}
}  // namespace

bool track_all(const SearchContext& ctx, PathCandidate& cand, std::string& reason) {
  std::vector<double> q = ctx.q_start;
  cand.tracks.clear();
  for (std::size_t k = 0; k < cand.segments.size(); ++k) {
    const PathSegment& seg = cand.segments[k];
    TrackResult tr = track_segment(ctx.scene, seg, q, ctx.incidences(seg.holds), seg.end_cf ? &ctx.incidences(*seg.end_cf) : nullptr);
    if (!tr.reached) {
      reason = to_string(cand.segments[k].kind) + " segment " + std::to_string(k) + ": " + tr.stop_reason;
      return false;
    }
    q = tr.q.back();
    cand.tracks.push_back(std::move(tr));
    if (k == 0 && !end_checks_out(ctx, cand, reason)) return false;
  }
  return true;
}



// Approach segments within CF_i through the given waypoints (slices follow them).
// ---- slices along a path
//
// A segment's rows are CF_i's equations (or CF_j's, in a departure) plus
// slice rows "f - value". The slice functions are coordinates (re-chosen
// where the path needs others to stay regular) and, in an arrival, the
// progress rows. Between segments the functions may switch: one row per
// switch segment, row(s) = (1 - s)(f - a) + s sigma (g - b), at a fixed
// configuration; with one row changing, the Jacobian's determinant is affine
// in s, so the sign sigma that gives it the same sign at both ends keeps the
// switch regular.
double determinant(const std::vector<QuadraticPolynomial>& rows, const std::vector<double>& q) {
  if (rows.size() != q.size()) return 0;  // (callers pass square systems)
  return jacobian_at(rows, q).determinant();
}

std::vector<QuadraticPolynomial> equation_rows(const ConstraintSystem& sys) {
  std::vector<QuadraticPolynomial> rows;
  for (const auto& e : sys.equations()) rows.push_back(e.poly);
  return rows;
}

// Measured on the paper's example (issue 16): a third of the search's time
// went to arrival candidates whose numeric path reached its targets at a
// configuration that is not CF_j, each built and tracked at 1, 4, 16 and 64
// segments before failing at s = 1. Here the end is checked once, before
// anything is built: corrected onto CF_j's equations, a box around it must
// not be free anywhere (a penetration certified over the box in double
// intervals). The tracked end of any candidate through these points is the
// numeric end corrected onto CF_j's equations too (with the slices fixed
// there instead of by least change), so it lies within about the
// correction's length of this point; the box's radius is 8 times that
// length, and at least 1e-9 of the scene (the search's own tolerance), so
// the tracked end is inside it, penetrates, and the tracker would reject it
// at s = 1. (Rejecting on anything the tracker's check at 1e-10 reports, an
// extra contact, an undecided concavity, was measured to lose a motion an
// earlier variant finds on the paper's example: those are decided
// otherwise a correction's length away.) A float decides only that the
// search gives up on this numeric path (DESIGN §5: the search finds
// candidates, certification decides).
bool arrival_end_is_free(const SearchContext& ctx, const std::string& variant, const std::vector<double>& end,
                         std::string& reason) {
  if (!ctx.options.reject_penetrating_ends) return true;
  NewtonResult snapped = project_onto(equation_rows(ctx.sys_j), end);
  if (!snapped.converged) return true;  // (left to the tracker)
  double scale = 1, moved = 0;
  for (std::size_t v = 0; v < end.size(); ++v) {
    scale = std::max(scale, std::fabs(snapped.q[v]));
    moved = std::max(moved, std::fabs(snapped.q[v] - end[v]));
  }
  const double radius = std::max(8 * moved, 1e-9 * scale);
  const Classification c = classify_near_point(ctx.scene, ctx.sys_j.incidences(), snapped.q, radius);
  if (!c.decided || c.free) return true;
  reason = "where the targets are reached: not free: " + describe(c.violations[0], ctx.scene);
  ++transition_stats().variants[variant_family(variant)].ended_not_free;
  return false;
}

double conditioning_of(const ConstraintSystem& sys, const std::vector<QuadraticPolynomial>& slices,
                       const std::vector<double>& q) {
  std::vector<QuadraticPolynomial> rows = equation_rows(sys);
  for (const auto& f : slices) rows.push_back(f);
  return smallest_singular(rows, q);
}

PathSegment base_segment(const SearchContext& ctx, PathSegment::Kind kind) {
  PathSegment seg;
  seg.kind = kind;
  seg.holds = ctx.cf_i;
  seg.rows = constant_rows(*ctx.from.system);
  return seg;
}

// Switches `current` to the functions of `target` at configuration q (values
// from q, exact where the target gives them). Rows with the same function
// stay put. On success `current` holds the target's (signed) functions.
bool switch_slices(const SearchContext& ctx, SliceSet& current, const SliceSet& target, const std::vector<double>& q,
                   std::vector<PathSegment>& out) {
  const std::size_t d = current.size();
  std::vector<int> match(d, -1);
  std::vector<bool> taken(target.size(), false);
  for (std::size_t m = 0; m < d; ++m) {
    for (std::size_t k = 0; k < target.size(); ++k) {
      if (!taken[k] && (target.f[k] == current.f[m] || scale(target.f[k], Rational(-1)) == current.f[m])) {
        match[m] = int(k);
        taken[k] = true;
        break;
      }
    }
  }
  for (std::size_t m = 0; m < d; ++m) {
    if (match[m] >= 0) continue;
    // The free target that keeps the system best conditioned here.
    double best = -1;
    std::size_t best_k = 0;
    for (std::size_t k = 0; k < target.size(); ++k) {
      if (taken[k]) continue;
      std::vector<QuadraticPolynomial> fs = current.f;
      fs[m] = target.f[k];
      const double c = conditioning_of(*ctx.from.system, fs, q);
      if (c > best) {
        best = c;
        best_k = k;
      }
    }
    if (best < 1e-9) return false;
    taken[best_k] = true;
    std::vector<QuadraticPolynomial> before = equation_rows(*ctx.from.system), after;
    for (const auto& f : current.f) before.push_back(f);
    after = before;
    after[before.size() - d + m] = target.f[best_k];
    const int sigma = determinant(before, q) * determinant(after, q) < 0 ? -1 : 1;
    const QuadraticPolynomial g = scale(target.f[best_k], Rational(sigma));
    const Rational b = exact(g.evaluate(q.data()));
    PathSegment seg = base_segment(ctx, PathSegment::Kind::Approach);
    for (std::size_t r = 0; r < d; ++r) {
      if (r == m) seg.rows.push_back(moving_row(current.f[r], current.value[r], g, b, "switch to " + target.label[best_k]));
      else seg.rows.push_back(moving_row(current.f[r], current.value[r], current.f[r], current.value[r], current.label[r]));
    }
    out.push_back(std::move(seg));
    current.f[m] = g;
    current.value[m] = b;
    current.label[m] = target.label[best_k];
  }
  return true;
}

// The best-conditioned coordinate slices next to the `fixed` slice functions
// at a few configurations; the set whose worst conditioning is best, keeping
// the current coordinates unless another set is much better.
std::vector<int> choose_coordinates(const SearchContext& ctx, const std::vector<QuadraticPolynomial>& fixed,
                                    const std::vector<std::vector<double>>& points, const std::vector<int>& current,
                                    double& worst_out) {
  const std::size_t N = ctx.from.system->variable_count();
  std::vector<QuadraticPolynomial> with_fixed = equation_rows(*ctx.from.system);
  for (const auto& f : fixed) with_fixed.push_back(f);
  // The rows of CF_i's equations and the fixed slices at each point, once:
  // a candidate's Jacobian is these and its coordinates' unit rows (what
  // conditioning_of builds from copies of the polynomials, the same
  // numbers; this runs some 10^5 times a generation).
  require_small(std::max(N, with_fixed.size()), "choose_coordinates");
  const auto n = static_cast<Eigen::Index>(N), m = static_cast<Eigen::Index>(with_fixed.size());
  std::vector<SmallMatrix> gradients;
  gradients.reserve(points.size());
  std::vector<double> g(N);
  for (const auto& p : points) {
    SmallMatrix G = SmallMatrix::Zero(m, n);
    for (Eigen::Index i = 0; i < m; ++i) {
      std::fill(g.begin(), g.end(), 0.0);
      with_fixed[std::size_t(i)].add_gradient(p.data(), g.data());
      for (Eigen::Index j = 0; j < n; ++j) G(i, j) = g[std::size_t(j)];
    }
    gradients.push_back(std::move(G));
  }
  auto worst_of = [&](const std::vector<int>& coords) {
    if (with_fixed.size() + coords.size() != N) return points.empty() ? 1e300 : 0.0;  // (as conditioning_of: only square systems)
    double w = 1e300;
    SmallMatrix J = SmallMatrix::Zero(n, n);
    for (const SmallMatrix& G : gradients) {
      J.setZero();
      J.topRows(m) = G;
      for (std::size_t c = 0; c < coords.size(); ++c) J(m + Eigen::Index(c), coords[c]) = 1.0;
      w = std::min(w, smallest_singular(J));
    }
    return w;
  };
  std::vector<std::vector<int>> candidates;
  if (!current.empty()) candidates.push_back(current);
  for (const auto& p : points) {
    std::vector<int> c = best_coordinate_slices(tangent_basis(with_fixed, p, N));
    std::sort(c.begin(), c.end());
    if (std::find(candidates.begin(), candidates.end(), c) == candidates.end()) candidates.push_back(c);
  }
  std::vector<int> best;
  double best_w = -1, current_w = -1;
  for (const auto& c : candidates) {
    const double w = worst_of(c);
    if (c == current) current_w = w;  // (candidates[0]: not recomputed below)
    if (w > best_w) {
      best_w = w;
      best = c;
    }
  }
  if (!current.empty()) {
    const double cw = current_w;
    if (cw >= 0.25 * best_w && cw > 1e-9) {
      best = current;
      best_w = cw;
    }
  }
  worst_out = best_w;
  return best;
}

// Segments through the waypoints, slices re-chosen per segment (switching
// where needed). The first `fixed` rows of `current` are progress rows that
// stay; at the last waypoint they take `final_values` exactly (an arrival's
// targets), and that segment carries the changing end.
bool follow_waypoints(const SearchContext& ctx, SliceSet& current, std::size_t fixed, const std::vector<double>& from,
                      const std::vector<std::vector<double>>& waypoints, const std::vector<Rational>* final_values,
                      PathSegment::Kind kind, std::vector<PathSegment>& out, std::string& reason) {
  std::vector<double> here = from;
  std::vector<int> coords;
  for (std::size_t m = fixed; m < current.size(); ++m) {
    // Only plain coordinate rows count as coordinates.
    const auto& t = current.f[m].terms();
    if (t.size() >= 1 && t.back().j < 0 && t.back().i >= 0 && t.back().c == 1) {
      bool plain = true;
      for (const auto& term : t) plain = plain && (term.i < 0 || term.i == t.back().i);
      if (plain) coords.push_back(t.back().i);
    }
  }
  if (coords.size() != current.size() - fixed) coords.clear();
  std::sort(coords.begin(), coords.end());
  std::vector<QuadraticPolynomial> fixed_f(current.f.begin(), current.f.begin() + long(fixed));
  for (std::size_t w = 0; w < waypoints.size(); ++w) {
    const bool last = w + 1 == waypoints.size();
    const std::vector<double>& to = waypoints[w];
    double worst = 0;
    std::vector<int> chosen = choose_coordinates(ctx, fixed_f, {here, to}, coords, worst);
    if (worst < 1e-9) {
      reason = "no regular slices along the path";
      return false;
    }
    if (chosen != coords) {
      SliceSet target;
      for (std::size_t m = 0; m < fixed; ++m) {
        target.f.push_back(current.f[m]);
        target.label.push_back(current.label[m]);
        target.value.push_back(current.value[m]);
      }
      for (int v : chosen) {
        target.f.push_back(coordinate(v));
        target.label.push_back("slice " + var_name(v));
        target.value.push_back(exact(here[std::size_t(v)]));
      }
      if (!switch_slices(ctx, current, target, here, out)) {
        reason = "no regular switch of slices along the path";
        return false;
      }
      coords = chosen;
    }
    PathSegment seg = base_segment(ctx, kind);
    if (last && final_values) {
      seg.end_cf = ctx.cf_j;
      seg.end_side = +1;
      seg.end_forced = ctx.driven_cf;
    }
    for (std::size_t m = 0; m < current.size(); ++m) {
      Rational next = exact(current.f[m].evaluate(to.data()));
      if (last && final_values && m < fixed) next = (*final_values)[m];
      seg.rows.push_back(moving_row(current.f[m], current.value[m], current.f[m], next, current.label[m]));
      current.value[m] = next;
    }
    out.push_back(std::move(seg));
    here = to;
  }
  return true;
}

// The slices a path starts with: a box state's own, or (exact state)
// well-conditioned coordinates at the exact configuration's exact values.
SliceSet initial_slices(const SearchContext& ctx) {
  SliceSet s;
  if (ctx.from.certificate->kind == StateCertificate::Kind::Box) {
    for (const auto& sl : ctx.from.certificate->slices) {
      s.f.push_back(coordinate(sl.variable));
      s.label.push_back("slice " + var_name(sl.variable));
      s.value.push_back(sl.value);
    }
    return s;
  }
  StartSlices st = start_slices(ctx.from, ctx.q_start, {});
  for (std::size_t m = 0; m < st.variables.size(); ++m) {
    s.f.push_back(coordinate(st.variables[m]));
    s.label.push_back("slice " + var_name(st.variables[m]));
    s.value.push_back(st.values[m]);
  }
  return s;
}

// ---- arrival: every change gains a constraint, reached at s = 1.
//
// Rows: CF_i's equations, one progress row per change (its target reached
// exactly at s = 1) and d_i - r coordinate slices following the waypoints.
// The path starts with the state's own slices, which switch (in place, one
// row at a time) into the progress rows and the chosen coordinates.
std::optional<PathCandidate> arrival_candidate(const SearchContext& ctx, const std::vector<std::vector<double>>& path,
                                               std::size_t segments, const std::vector<ArrivalProgress>& progress,
                                               std::string& reason, bool starts_at_fold,
                                               std::size_t approach_until) {
  const ConstraintSystem& sys = *ctx.from.system;
  const std::size_t r = progress.size();
  const int d = sys.dimension();
  if (d < int(r)) {
    reason = "CF_i has " + std::to_string(d) + " degrees of freedom, the changes need " + std::to_string(r);
    return std::nullopt;
  }
  // Progress rows scaled to unit gradient at the start (a rational factor),
  // so that they switch in and mix with coordinate slices without spoiling
  // the conditioning of the interpolated systems.
  SliceSet target;
  std::vector<Rational> targets;
  for (const auto& p : progress) {
    std::vector<double> grad(ctx.q_start.size(), 0.0);
    p.phi.add_gradient(ctx.q_start.data(), grad.data());
    double norm = 0;
    for (double x : grad) norm += x * x;
    norm = std::sqrt(norm);
    const Rational c = norm > 0 ? approximate_rational(1 / norm, 1e-3 / norm) : Rational(1);
    target.f.push_back(scale(p.phi, c));
    target.label.push_back(p.label);
    targets.push_back(p.target * c);
  }
  const bool exact_state = ctx.from.certificate->kind == StateCertificate::Kind::Exact;
  std::vector<Rational> exact_start;
  if (exact_state) {
    for (const auto& p : ctx.from.certificate->exact_vertices) {
      exact_start.push_back(p.x);
      exact_start.push_back(p.y);
    }
  }
  for (std::size_t c = 0; c < r; ++c) {
    target.value.push_back(exact_state ? target.f[c].evaluate_exact(exact_start) : exact(target.f[c].evaluate(ctx.q_start.data())));
  }
  // The progress rows serve as slices only where the residual falls
  // monotonically (after its last local maximum): before that, on a path
  // that goes the long way round, a progress row would turn back and fold.
  // (Switched in a little after that maximum, where the residual is
  // already falling: at the maximum itself the progress row is singular
  // along the path.)
  std::size_t monotone_from = 0;
  {
    std::vector<double> hs;
    for (std::size_t k = 0; k < path.size(); ++k) {
      double h = 0;
      for (std::size_t c = 0; c < r; ++c) h += std::fabs(target.f[c].evaluate(path[k].data()) - to_double(targets[c]));
      hs.push_back(h);
    }
    // (A staged path's preparation, up to `approach_until`, is approach
    // whatever the residual does there.)
    std::size_t peak = std::min(approach_until, hs.size() - 1);
    for (std::size_t k = peak + 1; k < hs.size(); ++k)
      if (hs[k] > hs[k - 1]) peak = k;
    monotone_from = peak;
    // A long-way path that starts at the residual's maximum shows no rise
    // (its first step already passes the maximum), but the start is a fold
    // all the same: a progress row there is satisfied on both sides.
    if (peak > approach_until || starts_at_fold) {
      while (monotone_from + 2 < hs.size() && hs[monotone_from] > 0.9 * hs[peak]) ++monotone_from;
    }
  }
  std::vector<std::vector<double>> before_points(path.begin(), path.begin() + long(monotone_from) + 1);
  std::vector<std::vector<double>> after_points(path.begin() + long(monotone_from), path.end());
  auto waypoints_of = [&](const std::vector<std::vector<double>>& pts) {
    std::vector<std::vector<double>> w;
    if (pts.size() < 2) return w;
    const std::vector<std::size_t> idx = subsample(pts.size(), segments);
    for (std::size_t k = 1; k < idx.size(); ++k) w.push_back(pts[idx[k]]);
    return w;
  };
  const std::vector<std::vector<double>> approach_w = waypoints_of(before_points);
  std::vector<std::vector<double>> waypoints = waypoints_of(after_points);
  if (waypoints.empty()) {
    reason = "no path";
    return std::nullopt;
  }
  const std::vector<double>& switch_at = after_points.front();
  for (std::size_t c = 0; c < r; ++c) {
    target.value[c] = exact_state && monotone_from == 0 ? target.f[c].evaluate_exact(exact_start)
                                                        : exact(target.f[c].evaluate(switch_at.data()));
  }
  double worst = 0;
  std::vector<int> coords = choose_coordinates(ctx, target.f, {switch_at, waypoints.front()}, {}, worst);
  if (worst < 1e-9) {
    reason = "no coordinate slices keep the change's system regular at the start";
    return std::nullopt;
  }
  for (int v : coords) {
    target.f.push_back(coordinate(v));
    target.label.push_back("slice " + var_name(v));
    target.value.push_back(exact_state && monotone_from == 0 ? exact_start[std::size_t(v)] : exact(switch_at[std::size_t(v)]));
  }
  PathCandidate cand;
  SliceSet current;
  if (exact_state && monotone_from == 0) {
    current = target;  // the exact state satisfies these rows exactly at s = 0
  } else {
    current = initial_slices(ctx);
    if (!approach_w.empty() &&
        !follow_waypoints(ctx, current, 0, ctx.q_start, approach_w, nullptr, PathSegment::Kind::Approach, cand.segments,
                          reason)) {
      return std::nullopt;
    }
    if (!switch_slices(ctx, current, target, switch_at, cand.segments)) {
      reason = "no regular switch to the progress rows";
      return std::nullopt;
    }
    // Progress rows first (the order follow_waypoints expects; row order
    // within a segment does not matter: junctions compare rows as sets).
    SliceSet ordered;
    std::vector<Rational> signed_targets;
    for (std::size_t c = 0; c < r; ++c) {
      for (std::size_t m = 0; m < current.size(); ++m) {
        if (current.f[m] == target.f[c] || current.f[m] == scale(target.f[c], Rational(-1))) {
          const int sigma = current.f[m] == target.f[c] ? 1 : -1;
          signed_targets.push_back(targets[c] * sigma);
          ordered.f.push_back(current.f[m]);
          ordered.label.push_back(current.label[m]);
          ordered.value.push_back(current.value[m]);
        }
      }
    }
    if (ordered.size() != r) {
      reason = "progress rows lost in the switch";
      return std::nullopt;
    }
    for (std::size_t m = 0; m < current.size(); ++m) {
      if (std::find(ordered.f.begin(), ordered.f.end(), current.f[m]) == ordered.f.end()) {
        ordered.f.push_back(current.f[m]);
        ordered.label.push_back(current.label[m]);
        ordered.value.push_back(current.value[m]);
      }
    }
    current = std::move(ordered);
    targets = signed_targets;
  }
  // Progress rows lead `current` now (exact state: by construction).
  if (!follow_waypoints(ctx, current, r, switch_at, waypoints, &targets, PathSegment::Kind::Change, cand.segments, reason)) {
    return std::nullopt;
  }
  cand.aimed_end = path.back();  // (the last waypoint: the slices' final values are its coordinates)
  return cand;
}

// ---- departure: every change loses a constraint (or a PC is removed), at s = 0.

const DepartureProgress& departure_rows_of(const SearchContext& ctx, std::size_t change) {
  if (ctx.departure_rows.size() != ctx.assignment.changes.size()) {
    throw std::logic_error("departure_rows_of: the search context was built without its changes' departure rows");
  }
  return ctx.departure_rows[change];
}

// The rank of the gradients of `rows` at q (numeric: it guides the search;
// the certificate is checked exactly).
int gradient_rank(const std::vector<QuadraticPolynomial>& rows, const std::vector<double>& q) {
  if (rows.empty()) return 0;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jacobian_at(rows, q));
  lu.setThreshold(1e-9);
  return int(lu.rank());
}

std::optional<PreparedDeparture> prepare_departure(const SearchContext& ctx, const std::vector<std::vector<double>>& approach,
                                                   std::string& reason) {
  const ConstraintSystem& sys_i = *ctx.from.system;
  const ConstraintSystem& sys_j = ctx.sys_j;
  PreparedDeparture prep;
  std::vector<PreparedDeparture::Progress>& progress = prep.progress;
  // Changes before removals: when rows must be dropped as redundant (below),
  // a change's row says what the end CF is in the form the checker's closure
  // reads directly (a link parallel to an edge through a common point lies
  // on it), where a removal's coordinates would need two points known apart.
  for (bool removals : {false, true}) {
    for (std::size_t k = 0; k < ctx.assignment.changes.size(); ++k) {
      const PcChange& c = ctx.assignment.changes[k];
      if (!c.down() || (c.action == PcChange::Action::Remove) != removals) continue;
      const DepartureProgress& d = departure_rows_of(ctx, k);
      for (std::size_t k = 0; k < d.phi.size(); ++k) progress.push_back({d.phi[k], d.start[k], d.direction[k], d.label, 0});
    }
  }
  const std::size_t lost = sys_i.equations().size() - std::min(sys_i.equations().size(), sys_j.equations().size());
  if (sys_j.equations().size() > sys_i.equations().size() || progress.size() < lost) {
    reason = "the departure changes the number of independent constraints (" + std::to_string(sys_i.equations().size()) +
             " -> " + std::to_string(sys_j.equations().size()) + " + " + std::to_string(progress.size()) + ")";
    return std::nullopt;
  }
  // Approach within CF_i, slices re-chosen along it where needed. From a box
  // state at least one segment, so that the path starts with the state's own
  // system; an exact state is left at once when there is no approach (the
  // departure's G(., 0) vanishes exactly at its configuration, and the
  // predicates that vanish there get the mean value form).
  std::vector<std::vector<double>> waypoints = approach;
  const bool leave_at_once = waypoints.empty() && ctx.from.certificate->kind == StateCertificate::Kind::Exact;
  if (waypoints.empty()) waypoints.push_back(ctx.q_start);
  SliceSet current = initial_slices(ctx);
  if (!leave_at_once && !follow_waypoints(ctx, current, 0, ctx.q_start, waypoints, nullptr, PathSegment::Kind::Approach,
                                          prep.approach.segments, reason)) {
    return std::nullopt;
  }
  const std::vector<double>& junction = waypoints.back();
  prep.junction = junction;
  if (progress.size() != lost) {
    // A change may lose fewer constraints than its rows say, when the kept
    // PCs already force part of it: two links lying on one edge line (DESIGN
    // §4's {e1-e0, e1-e1, v1-v2}) make one end of each e-e and one
    // coordinate of the joint at the corner redundant. Keep the rows that
    // are independent of CF_j's equations (and of each other) there. (The
    // end CF then follows from the rows with facts of the junction's box,
    // points apart or off a line: proofs/ derives it that way too.)
    std::vector<QuadraticPolynomial> basis;
    for (const auto& e : sys_j.equations()) basis.push_back(e.poly);
    int rank = gradient_rank(basis, junction);
    std::vector<PreparedDeparture::Progress> kept;
    for (const auto& p : progress) {
      basis.push_back(p.phi);
      const int r = gradient_rank(basis, junction);
      if (r > rank) {
        kept.push_back(p);
        rank = r;
      } else {
        basis.pop_back();
      }
    }
    if (kept.size() != lost) {
      reason = "the departure changes the number of independent constraints (" + std::to_string(sys_i.equations().size()) +
               " -> " + std::to_string(sys_j.equations().size()) + " + " + std::to_string(kept.size()) + " independent of " +
               std::to_string(progress.size()) + ")";
      return std::nullopt;
    }
    progress = std::move(kept);
  }
  for (auto& p : progress) {
    // The progress moves by about departure_step * size in configuration space.
    std::vector<double> g(junction.size(), 0.0);
    p.phi.add_gradient(junction.data(), g.data());
    for (double x : g) p.gradient += x * x;
    p.gradient = std::sqrt(p.gradient);
    if (p.gradient == 0) {
      reason = "a departure progress row has no gradient";
      return std::nullopt;
    }
    const double step = ctx.options.departure_step * ctx.size * p.gradient;
    for (int dir : {-1, 1}) {
      if (p.direction == 0 || p.direction == dir) {
        p.moved_to[dir > 0] = p.start + approximate_rational(dir * step, 1e-3 * step);
      }
    }
  }
  prep.equations = constant_rows(sys_j);
  for (std::size_t m = 0; m < current.size(); ++m) {
    prep.slices.push_back(moving_row(current.f[m], current.value[m], current.f[m], current.value[m], current.label[m]));
  }
  return prep;
}

PathSegment departure_segment(const SearchContext& ctx, const PreparedDeparture& prep, const std::vector<int>& signs) {
  PathSegment seg;
  seg.kind = PathSegment::Kind::Departure;
  seg.holds = ctx.cf_j;
  seg.end_cf = ctx.cf_i;
  seg.end_side = -1;
  seg.rows = prep.equations;
  std::size_t sign_index = 0;
  for (const auto& p : prep.progress) {
    int dir = p.direction;
    if (dir == 0) dir = signs[sign_index++ % std::max<std::size_t>(1, signs.size())];
    seg.rows.push_back(moving_row(p.phi, p.start, p.phi, p.moved_to[dir > 0], p.label));
  }
  seg.rows.insert(seg.rows.end(), prep.slices.begin(), prep.slices.end());
  return seg;
}

bool track_departure(const SearchContext& ctx, PreparedDeparture& prep, const std::vector<int>& signs,
                     PathCandidate& out, std::string& reason) {
  PathSegment seg = departure_segment(ctx, prep, signs);
  if (!prep.approach_tracked) {
    // Measured on the paper's example (issue 16): departures after a long
    // approach (a pivot, a walk) mostly fail at the departure's first step,
    // after the approach was tracked for it (1.7 ms each after a pivot).
    // The approach ends where its numeric path does (its slices take their
    // values there): the departure tracked from that point first, a failure
    // there that is decided (not free, another CF) fails this sign choice
    // without the approach tracked. Undecided or stalled, the tracked
    // approach's end, a rounding away, may differ: tracked then. (A search
    // heuristic, not a proof: the tracked approach may end elsewhere, on
    // another branch, or take other steps. Measured: the paper's, notch,
    // channel and segment-triangle graphs unchanged; on a 4-link square one
    // approach jumped branches and its departure would have been missed,
    // the graph the same all the same. Off: check_ends_before_tracking.)
    if (ctx.options.check_ends_before_tracking && !prep.approach.segments.empty() && !prep.junction.empty()) {
      TrackResult guess = track_segment(ctx.scene, seg, prep.junction, ctx.incidences(seg.holds),
                                        seg.end_cf ? &ctx.incidences(*seg.end_cf) : nullptr);
      if (!guess.reached && guess.stopped_decided) {
        reason = "departure segment " + std::to_string(prep.approach.segments.size()) + ": " + guess.stop_reason;
        ++transition_stats().variants[variant_family(out.variant)].failed_before_tracking;
        return false;
      }
    }
    prep.approach_tracked = true;
    prep.approach_ok = track_all(ctx, prep.approach, prep.approach_failure);
  }
  if (!prep.approach_ok) {
    reason = prep.approach_failure;
    return false;
  }
  // Tracked before the approach is copied into the candidate: most
  // departures fail at their first step (25 000 of the paper's builds).
  const std::vector<double>& q0 = prep.approach.tracks.empty() ? ctx.q_start : prep.approach.tracks.back().q.back();
  TrackResult tr = track_segment(ctx.scene, seg, q0, ctx.incidences(seg.holds), seg.end_cf ? &ctx.incidences(*seg.end_cf) : nullptr);
  if (!tr.reached) {
    reason = "departure segment " + std::to_string(prep.approach.segments.size()) + ": " + tr.stop_reason;
    return false;
  }
  out = prep.approach;
  out.segments.push_back(std::move(seg));
  out.tracks.push_back(std::move(tr));
  return true;
}

int free_sign_rows(const SearchContext& ctx) {
  int free_rows = 0;
  for (std::size_t k = 0; k < ctx.assignment.changes.size(); ++k) {
    if (!ctx.assignment.changes[k].down()) continue;
    for (int dir : departure_rows_of(ctx, k).direction) free_rows += dir == 0;
  }
  return free_rows;
}


}  // namespace transition_detail

}  // namespace csgen
