#include "csgen/motion/transition.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <array>
#include <functional>
#include <map>

#include "csgen/motion/newton.h"
#include "csgen/motion/tracking.h"
#include "transition_search.h"

namespace csgen {

std::string to_string(TransitionOutcome::Status s) {
  switch (s) {
    case TransitionOutcome::Status::Valid: return "valid";
    case TransitionOutcome::Status::Rejected: return "rejected";
    case TransitionOutcome::Status::Uncertified: return "uncertified";
  }
  return "?";
}

std::string variant_family(const std::string& variant) {
  std::string f = variant.substr(0, variant.find(" signs "));
  if (f.rfind("reverse-end", 0) == 0) f = "reverse-end";
  return f;
}

void TransitionStats::merge(const TransitionStats& o) {
  for (const auto& [k, v] : o.found_by_variant) found_by_variant[k] += v;
  for (const auto& [k, v] : o.variants) {
    VariantTally& t = variants[k];
    t.tried += v.tried;
    t.tracked += v.tracked;
    t.valid += v.valid;
    t.seconds += v.seconds;
  }
  mixed += o.mixed;
  rejected += o.rejected;
  seconds_search += o.seconds_search;
  seconds_certify += o.seconds_certify;
  pieces += o.pieces;
  segments += o.segments;
  uncertified += o.uncertified;
  valid += o.valid;
}

TransitionStats& transition_stats() {
  thread_local TransitionStats s;
  return s;
}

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
double smallest_singular(const std::vector<QuadraticPolynomial>& rows, const std::vector<double>& q) {
  const std::size_t n = q.size();
  if (rows.size() != n) return 0;
  const Eigen::MatrixXd J = jacobian_at(rows, q);
  // A cheap estimate of the smallest singular value: the last pivot of a
  // column-pivoted QR (exact up to a modest factor; a guide only).
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J);
  const Eigen::MatrixXd& R = qr.matrixR();
  double last = std::fabs(R(static_cast<Eigen::Index>(n) - 1, static_cast<Eigen::Index>(n) - 1));
  return last;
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

// ------------------------------------------------------- path certification

struct CertifyPathResult {
  bool ok = false;
  std::string reason;
  WitnessPath path;
  int pieces = 0, mpfi_pieces = 0;
};

// Newton correction of a point on G(., s) and the tangent there.
struct PointOnPath {
  bool ok = false;
  std::vector<double> q, t;
};

PointOnPath point_on(const PathSegment& seg, std::vector<double> q, double s) {
  const std::size_t n = q.size();
  double scale = 1;
  for (double v : q) scale = std::max(scale, std::fabs(v));
  PointOnPath p;
  for (int it = 0; it < 12; ++it) {
    std::vector<double> f = evaluate(seg, q, s), J = jacobian_q(seg, q, s);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), static_cast<Eigen::Index>(n),
                                                                                          static_cast<Eigen::Index>(n));
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(Jm);
    if (!(std::fabs(lu.determinant()) > 0)) return p;
    Eigen::Map<Eigen::VectorXd> F(f.data(), static_cast<Eigen::Index>(n));
    Eigen::VectorXd dx = lu.solve(F);
    for (std::size_t i = 0; i < n; ++i) q[i] -= dx(static_cast<Eigen::Index>(i));
    if (dx.cwiseAbs().maxCoeff() <= 1e-15 * scale) break;
  }
  std::vector<double> J = jacobian_q(seg, q, s), gs = derivative_s(seg, q);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), static_cast<Eigen::Index>(n),
                                                                                        static_cast<Eigen::Index>(n));
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(Jm);
  if (!(std::fabs(lu.determinant()) > 0)) return p;
  Eigen::Map<Eigen::VectorXd> G(gs.data(), static_cast<Eigen::Index>(n));
  Eigen::VectorXd t = -lu.solve(G);
  p.q = q;
  p.t.assign(t.data(), t.data() + n);
  p.ok = std::isfinite(max_abs(p.t)) && max_abs(evaluate(seg, q, s)) <= 1e-10 * scale * scale;
  return p;
}

bool box_inside(const Box& inner, const Box& outer) {
  for (std::size_t i = 0; i < inner.size(); ++i)
    if (inner.lo[i] < outer.lo[i] || inner.hi[i] > outer.hi[i]) return false;
  return true;
}

// Where q at the start of a segment or piece is known to lie.
struct StartKnowledge {
  std::optional<std::vector<Rational>> point;  // an exact zero of G(., s_start)
  std::optional<Box> box;                      // the zero lies in this box ...
  bool box_has_unique_zero = false;            // ... which is a certified unique-zero box of G(., s_start)
  std::optional<DoubleBox> enclosure;          // the previous piece's enclosure at the shared s
};

// Rough bounds of the incoming zero, for sizing the next tube (a guess only).
std::optional<DoubleBox> incoming_bounds(const StartKnowledge& k) {
  if (k.enclosure) return k.enclosure;
  if (!k.box) return std::nullopt;
  DoubleBox b;
  for (std::size_t i = 0; i < k.box->size(); ++i) {
    b.lo.push_back(to_double(k.box->lo[i]));
    b.hi.push_back(to_double(k.box->hi[i]));
  }
  return b;
}

// The tube's unique zero at its s_lo is the incoming zero.
bool chains_into(const StartKnowledge& k, const Tube& tube, const DoubleBox& image) {
  // The previous enclosure lies in the tube (the common, all-double case).
  if (k.enclosure) return inside_tube_at(*k.enclosure, tube, tube.s_lo);
  const Box tube0 = tube_at_exact(tube, rational_from_double(tube.s_lo));
  if (k.point) return tube0.contains(*k.point);
  if (!k.box) return false;
  // The incoming box lies in the tube; or the tube's enclosure lies in a
  // box with a unique zero of the same system: the same conclusion.
  if (box_inside(*k.box, tube0)) return true;
  return k.box_has_unique_zero && box_inside(enclosure_at(tube, image, tube.s_lo).exact(), *k.box);
}

// The chain's vertices at s = 0 of a departure that starts at an exact
// point (the exact state's configuration, nothing before it).
std::optional<std::vector<ExactPoint>> exact_departure_start(const PathSegment& seg, const StartKnowledge& start) {
  if (seg.end_side >= 0 || !start.point) return std::nullopt;
  std::vector<ExactPoint> pts;
  for (std::size_t i = 0; i + 1 < start.point->size(); i += 2) pts.push_back({(*start.point)[i], (*start.point)[i + 1]});
  return pts;
}

bool piece_touches_end(const PathSegment& seg, const Tube& t) {
  return (seg.end_side > 0 && t.s_hi == 1) || (seg.end_side < 0 && t.s_lo == 0);
}

// v rounded outwards (dir < 0: down, dir > 0: up) to `bits` significant
// bits: a short number in the certificate that still bounds v.
double short_outward(double v, int dir, int bits) {
  if (v == 0) return 0;
  int e = 0;
  const double m = std::ldexp(std::frexp(v, &e), bits);  // |m| in [2^(bits-1), 2^bits)
  return std::ldexp(dir > 0 ? std::ceil(m) : std::floor(m), e - bits);
}
// Widened by 2^-20 of its size before rounding: a checker whose arithmetic
// differs in the last bits (another preconditioner, other rounding) still
// finds its own enclosure inside the stored one.
// (Components that are tiny next to their tube, sums with cancellation,
// get an absolute slack of 2^-26 of the tube's radius as well.)
DoubleBox short_outward(const DoubleBox& b, const std::vector<double>* radius = nullptr) {
  DoubleBox out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double slack = std::ldexp(std::max(std::fabs(b.lo[i]), std::fabs(b.hi[i])), -20) +
                         (radius ? std::ldexp((*radius)[i], -26) : 0.0);
    out.lo.push_back(short_outward(b.lo[i] - slack, -1, 8));
    out.hi.push_back(short_outward(b.hi[i] + slack, +1, 8));
  }
  return out;
}
bool box_inside(const DoubleBox& inner, const DoubleBox& outer) {
  if (inner.size() != outer.size()) return false;
  for (std::size_t i = 0; i < inner.size(); ++i)
    if (inner.lo[i] < outer.lo[i] || inner.hi[i] > outer.hi[i]) return false;
  return true;
}

// A radius rounded up to three significant bits.
double short_radius(double r) { return short_outward(r, +1, 3); }

// Classification of a piece: the segment's CF over the whole piece (mean
// value form next to a changing end), and freeness. The velocity enclosure
// is computed and stored (generation) or recomputed and checked against
// the stored one (re-checking), then used as stored.
std::string classify_piece(const Scene& scene, const PathSegment& seg, const IncidenceStructure& holds,
                           const IncidenceStructure* end, const std::vector<double>& Y,
                           CertifiedPiece& piece, bool check_stored_velocity = false,
                           const std::vector<ExactPoint>* exact_end = nullptr) {
  const DoubleBox hull = tube_hull(piece.tube);
  BoxClassification bc;
  if (end && piece_touches_end(seg, piece.tube)) {
    std::optional<DoubleBox> v = derivative_enclosure(seg, hull, piece.tube.s_lo, piece.tube.s_hi, Y);
    if (!v) return "no derivative enclosure next to the changing end";
    if (!check_stored_velocity) {
      piece.velocity = short_outward(*v);
    } else if (!piece.velocity) {
      return "the derivative enclosure next to the changing end is missing";
    } else if (!box_inside(*v, *piece.velocity)) {
      return "the stored derivative enclosure does not hold q'(s)";
    }
    bc = classify_piece_near_end(scene, holds, hull, *end, *piece.velocity, seg.end_side, exact_end);
  } else {
    bc = classify_piece_box(scene, holds, hull);
  }
  const Classification& c = bc.classification;
  if (!c.decided) return "undecided: " + c.undecided_at;
  if (!c.free) return "not free: " + describe(c.violations[0], scene);
  if (c.cf != seg.holds) return "CF " + to_string(c.cf) + " instead of " + to_string(seg.holds);
  piece.predicates = std::move(bc.tally);
  return {};
}

// x rounded to the nearest multiple of 2^k.
double round_to_grid(double x, int k) { return std::ldexp(std::nearbyint(std::ldexp(x, -k)), k); }

// The parametric test in double intervals, then (close to giving up on a
// piece) in MPFI of rising precision.
ParametricResult parametric_with_fallback(const PathSegment& seg, const Tube& tube, const std::vector<double>& Y,
                                          bool escalate) {
  ParametricResult r = parametric_krawczyk(seg, tube, Y);
  if (r.passed || !escalate) return r;
  for (int bits : {113, 226}) {
    ParametricResult m = parametric_krawczyk(seg, tube, Y, bits);
    if (m.passed) return m;
  }
  return r;
}

struct SegmentCertification {
  bool ok = false;
  std::string reason;
  CertifiedSegment certified;
  Box end_enclosure;
  bool end_tightened = false;  // end_enclosure is a unique-zero box of G(., 1)
  std::vector<Rational> end_centre;
};

// A small box around q(1) inside the last tube that passes a point Krawczyk
// test of G(., 1): a tight start for the next segment.
bool tighten_at_one(const PathSegment& seg, const Tube& last, const std::vector<double>& guess, double scale,
                    std::initializer_list<double> relative_radii, Box& box, std::vector<Rational>& centre,
                    const std::function<bool(const Box&)>& accept) {
  PointOnPath p = point_on(seg, guess, 1.0);
  if (!p.ok) return false;
  const SquareSystem g1 = at(seg, Rational(1));
  std::optional<RationalMatrix> Y = double_preconditioner(g1, p.q);
  if (!Y) return false;
  const Box tube1 = tube_at_exact(last, Rational(1));
  std::vector<Rational> c;
  for (double v : p.q) c.push_back(exact(v));
  for (double rel : relative_radii) {
    Box small = Box::around(p.q, std::vector<double>(p.q.size(), rel * scale));
    if (box_inside(small, tube1) && krawczyk_test_double(g1, small, c, *Y).passed && accept(small)) {
      box = std::move(small);
      centre = c;
      return true;
    }
  }
  return false;
}

// Re-checks a tightened box: inside the last tube at s = 1 and a passed point
// Krawczyk test of G(., 1) about `centre` (preconditioner recomputed).
bool point_krawczyk_at_one(const PathSegment& seg, const Tube& last, const Box& box, const std::vector<Rational>& centre) {
  if (box.size() != seg.size() || centre.size() != seg.size()) return false;
  if (!box_inside(box, tube_at_exact(last, Rational(1)))) return false;
  const SquareSystem g1 = at(seg, Rational(1));
  std::vector<double> c;
  for (const auto& v : centre) c.push_back(to_double(v));
  std::optional<RationalMatrix> Y = double_preconditioner(g1, c);
  return Y && krawczyk_test_double(g1, box, centre, *Y).passed;
}

// The incidence structures of a path's two CFs, CF_i's and CF_j's (built
// once per search).
struct PathStructures {
  const ConstraintSystem& sys_i;
  const ConstraintSystem& sys_j;
  const IncidenceStructure& of(const ContactFormation& cf) const {
    return cf == sys_i.cf() ? sys_i.incidences() : sys_j.incidences();
  }
};

SegmentCertification certify_segment(const Scene& scene, const PathStructures& structures, const PathSegment& seg,
                                     const TrackResult& track, const StartKnowledge& start, int depth) {
  SegmentCertification out;
  out.certified.segment = seg;
  out.certified.pieces.reserve(64);
  const std::size_t n = seg.size();
  // A departure from an exact point (an exact state left at once): its
  // configuration at s = 0 is known exactly.
  const std::optional<std::vector<ExactPoint>> exact_start = exact_departure_start(seg, start);
  const IncidenceStructure& holds = structures.of(seg.holds);
  const IncidenceStructure* end = seg.end_cf ? &structures.of(*seg.end_cf) : nullptr;
  double scale = 1;
  for (const auto& q : track.q)
    for (double v : q) scale = std::max(scale, std::fabs(v));
  auto guess_at = [&](double s) {
    // Linear interpolation between the tracked samples around s (Newton
    // then needs a step or two).
    std::size_t k = 0;
    while (k + 1 < track.s.size() && track.s[k + 1] <= s) ++k;
    if (k + 1 >= track.s.size()) return track.q[k];
    const double w = (s - track.s[k]) / (track.s[k + 1] - track.s[k]);
    std::vector<double> q(track.q[k].size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = (1 - w) * track.q[k][i] + w * track.q[k + 1][i];
    return q;
  };
  static const bool debug = std::getenv("CSGEN_DEBUG_PIECES") != nullptr;
  // Newton's points on the path by s (dyadic, so exact as keys); those
  // behind the current piece are dropped as it moves on.
  std::map<double, PointOnPath> points;
  auto on_path = [&](double s) -> const PointOnPath& {
    auto it = points.find(s);
    if (it == points.end()) it = points.emplace(s, point_on(seg, guess_at(s), s)).first;
    return it->second;
  };
  int successes_at_h = 0;  // double the step only after two successes in a row
  // s values are dyadic rationals with at most depth + 1 bits (depth <= 30):
  // every sum and half below is exact in double.
  double s_a = 0;
  double h = 0.25;
  const double h_min = std::ldexp(1.0, -depth);
  double end_span = 4.0;  // the span of the last attempt of a piece up to s = 1
  StartKnowledge incoming = start;
  while (s_a < 1) {
    if (h < h_min) {
      out.reason += " (pieces down to 2^-" + std::to_string(depth) + " near s = " + std::to_string(s_a) + ")";
      return out;
    }
    const double s_b = std::min(1.0, s_a + h);
    const double sm = 0.5 * (s_a + s_b);
    // Points on the path, each computed once: a piece's start is the last
    // piece's end, and after a halving the new end is the old middle.
    const PointOnPath& pa = on_path(s_a);
    const PointOnPath& pb = on_path(s_b);
    const PointOnPath& mid = on_path(sm);
    if (!mid.ok || !pa.ok || !pb.ok) {
      out.reason = "Newton lost the path near s = " + std::to_string(sm);
      h /= 2;
      successes_at_h = 0;
      continue;
    }
    // The centre line is the secant through the path's points at both ends,
    // so consecutive pieces meet on the path; the tube covers the path's
    // deviation from the secant (measured at the middle) and the incoming
    // enclosure at s_a.
    Tube tube;
    tube.s_lo = s_a;
    tube.s_hi = s_b;
    const std::optional<DoubleBox> before = incoming_bounds(incoming);
    bool too_fat = false;
    auto radius_needed = [&](std::size_t i, double c, double t) {
      double need = 3 * std::fabs(mid.q[i] - c) + 1e-9 * scale;
      if (before) {
        const double line_a = c + (s_a - sm) * t;
        need = std::max(need, 1.5 * std::max(line_a - before->lo[i], before->hi[i] - line_a));
      }
      return need;
    };
    for (std::size_t i = 0; i < n; ++i) {
      double c = 0.5 * (pa.q[i] + pb.q[i]);
      double t = (pb.q[i] - pa.q[i]) / (s_b - s_a);
      // Round the centre line to a grid 2^-12 of the tube's radius: it moves
      // by a negligible fraction of the tube, and the certificate's numbers
      // get short.
      const double rough = radius_needed(i, c, t);
      c = round_to_grid(c, std::ilogb(rough) - 12);
      t = round_to_grid(t, std::ilogb(rough / (s_b - s_a)) - 12);
      const double need = radius_needed(i, c, t);
      tube.centre.push_back(c);
      tube.tangent.push_back(t);
      tube.radius.push_back(short_radius(need));
      // Thin tubes keep enclosures (and the predicates over them) tight: a
      // path that strays from its secant by more than 1e-3 of the scale gets
      // shorter pieces instead of a fatter tube.
      too_fat = too_fat || tube.radius.back() > 1e-3 * scale;
    }
    if (too_fat && h > h_min) {
      h /= 2;
      successes_at_h = 0;
      continue;
    }
    const std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
    if (!Y) {
      out.reason = "singular segment system near s = " + std::to_string(sm);
      return out;
    }
    ParametricResult pr;
    bool passed = false;
    for (int inflate = 0; inflate < 2 && !passed; ++inflate) {
      // MPFI only where double rounding can matter: tubes thinner than
      // 1e-11 of the scene (rounding errors of G are ~1e-16 of scale^2).
      double thinnest = INFINITY;
      for (double r : tube.radius) thinnest = std::min(thinnest, r);
      pr = parametric_with_fallback(seg, tube, *Y, /*escalate=*/thinnest < 1e-11 * scale);
      if (pr.passed) {
        pr.image = short_outward(pr.image, &tube.radius);  // stored as the piece's enclosure
        passed = chains_into(incoming, tube, pr.image);
        if (!passed) out.reason = "pieces do not chain near s = " + std::to_string(s_a);
      } else {
        out.reason = "parametric Krawczyk failed near s = " + std::to_string(sm);
      }
      if (debug) {
        std::fprintf(stderr, "piece [%.9g, %.9g] krawczyk %d (%d bits) chain %d contraction %g fail %d R0 %g\n", s_a, s_b,
                     pr.passed, pr.precision_bits, passed, pr.contraction, pr.failing_component, tube.radius[0]);
      }
      if (passed) break;
      // epsilon-inflation: widen the tube where K or the incoming enclosure did not fit.
      for (std::size_t i = 0; i < n; ++i) {
        double need = 2 * tube.radius[i];
        if (!pr.image.lo.empty()) need = std::max(need, 2 * std::max(-pr.image.lo[i], pr.image.hi[i]));
        tube.radius[i] = short_radius(need);
      }
    }
    if (!passed) {
      h /= 2;
      successes_at_h = 0;
      continue;
    }
    CertifiedPiece piece{tube, pr.precision_bits, pr.image, std::nullopt, {}};
    std::string problem = classify_piece(scene, seg, holds, end, *Y, piece, false, exact_start ? &*exact_start : nullptr);
    if (!problem.empty() && seg.end_side > 0 && s_b < 1 && 1 - s_a <= end_span / 4) {
      // Near an arrival's end the predicates that vanish there are tiny but
      // certified only by the mean value form on the piece that reaches the
      // end: try one piece from here to s = 1 (again each time the
      // remaining span has shrunk fourfold).
      end_span = 1 - s_a;
      h = end_span;
      continue;
    }
    if (!problem.empty()) {
      if (debug) std::fprintf(stderr, "piece [%.9g, %.9g] classification: %s\n", s_a, s_b, problem.c_str());
      out.reason = problem + " on s in [" + std::to_string(s_a) + ", " + std::to_string(s_b) + "]";
      h /= 2;
      successes_at_h = 0;
      continue;
    }
    incoming = StartKnowledge{std::nullopt, std::nullopt, false, enclosure_at(tube, pr.image, s_b)};
    out.certified.pieces.push_back(std::move(piece));
    points.erase(points.begin(), points.lower_bound(s_b));
    s_a = s_b;
    if (++successes_at_h >= 2) {
      h = std::min(2 * h, 0.5);
      successes_at_h = 0;
    }
  }
  if (seg.end_forced &&
      !forces_with_strict_facts(scene, *seg.end_forced, *seg.end_cf, tube_at_exact(out.certified.pieces.back().tube, Rational(1)))) {
    out.reason = "the changes not driving the motion do not follow at its end from " + to_string(*seg.end_forced) +
                 " and the end's strict facts";
    return out;
  }
  out.end_enclosure = incoming.enclosure->exact();
  // A tight enclosure of q(1) for the next segment.
  out.end_tightened = tighten_at_one(seg, out.certified.pieces.back().tube, track.q.back(), scale, {1e-10, 1e-12},
                                     out.end_enclosure, out.end_centre, [](const Box&) { return true; });
  out.ok = true;
  return out;
}

// Pieces are halved down to 2^-depth of s before a segment is given up.
// The search certifies at kSearchDepth; a path left uncertified because a
// predicate stayed undecided (it passes a vertex of A at a small distance)
// is tried once more at kGrazingDepth, whose thinner boxes can see it apart
// (always at kGrazingDepth, that made earlier variants win with paths of
// thousands of pieces: the paper example's file 34 % larger).
constexpr int kSearchDepth = 16, kGrazingDepth = 24;

CertifyPathResult certify_path(const Scene& scene, const StateAnchor& from, const ConstraintSystem& sys_j,
                               const PathCandidate& cand, int depth) {
  const PathStructures structures{*from.system, sys_j};
  CertifyPathResult out;
  StartKnowledge start;
  if (from.certificate->kind == StateCertificate::Kind::Exact) {
    std::vector<Rational> point;
    for (const auto& p : from.certificate->exact_vertices) {
      point.push_back(p.x);
      point.push_back(p.y);
    }
    // The exact configuration must be an exact zero of the first segment at s = 0.
    for (const auto& row : cand.segments[0].rows) {
      if (row.p0.evaluate_exact(point) != 0) {
        out.reason = "the exact start is not a zero of the path's system (" + row.label + ")";
        return out;
      }
    }
    start.point = point;
  } else {
    start.box = from.certificate->box;
    start.box_has_unique_zero = true;
  }
  for (std::size_t k = 0; k < cand.segments.size(); ++k) {
    SegmentCertification sc = certify_segment(scene, structures, cand.segments[k], cand.tracks[k], start, depth);
    if (!sc.ok) {
      out.reason = to_string(cand.segments[k].kind) + " segment " + std::to_string(k) + ": " + sc.reason;
      return out;
    }
    for (const auto& p : sc.certified.pieces) {
      ++out.pieces;
      if (p.precision_bits > 53) ++out.mpfi_pieces;
    }
    sc.certified.end_box = sc.end_enclosure;
    sc.certified.end_tightened = sc.end_tightened;
    sc.certified.end_centre = sc.end_centre;
    out.path.segments.push_back(std::move(sc.certified));
    start = StartKnowledge{std::nullopt, sc.end_enclosure, sc.end_tightened, std::nullopt};
  }
  // The endpoint: a certified configuration of CF_j.
  const PathSegment& last = cand.segments.back();
  const ContactFormation cf_end = last.end_side > 0 ? *last.end_cf : last.holds;
  const IncidenceStructure& end_structure = structures.of(cf_end);
  Box endpoint = *start.box;
  BoxClassification bc = classify_box_double(scene, end_structure, endpoint);
  if (!bc.classification.decided) {
    // Tighten: a point Krawczyk test of G(., 1) in a small box inside the last tube.
    double scale = 1;
    for (double v : cand.tracks.back().q.back()) scale = std::max(scale, std::fabs(v));
    Box small;
    std::vector<Rational> centre;
    auto decided = [&](const Box& b) {
      BoxClassification tight = classify_box_double(scene, end_structure, b);
      if (!tight.classification.decided) return false;
      bc = std::move(tight);
      return true;
    };
    if (tighten_at_one(last, out.path.segments.back().pieces.back().tube, cand.tracks.back().q.back(), scale,
                       {1e-11, 1e-13}, small, centre, decided)) {
      endpoint = small;
      out.path.endpoint_tightened = true;
      out.path.endpoint_centre = centre;
    }
  }
  const Classification& c = bc.classification;
  if (!c.decided) {
    out.reason = "the endpoint's CF is undecided: " + c.undecided_at;
    return out;
  }
  if (!c.free) {
    out.reason = "the endpoint is not free: " + describe(c.violations[0], scene);
    return out;
  }
  if (c.cf != cf_end) {
    out.reason = "the endpoint has CF " + to_string(c.cf) + ", not " + to_string(cf_end);
    return out;
  }
  out.path.endpoint = endpoint;
  out.ok = true;
  return out;
}

// -------------------------------------------------------------- the search

// A CF_i-compliant route from q_start to a hint (nullopt: it leaves CF_i).
std::optional<std::vector<std::vector<double>>> compliant_route(const SearchContext& ctx, const std::vector<double>& hint) {
  return csgen::compliant_route(ctx.scene, *ctx.from.system, ctx.q_start, hint, ctx.size, 0.01);
}

// Numerically tracks the candidate's segments one after another.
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
struct SliceSet {
  std::vector<QuadraticPolynomial> f;
  std::vector<std::string> label;
  std::vector<Rational> value;
  std::size_t size() const { return f.size(); }
};

double determinant(const std::vector<QuadraticPolynomial>& rows, const std::vector<double>& q) {
  if (rows.size() != q.size()) return 0;  // (callers pass square systems)
  return jacobian_at(rows, q).determinant();
}

std::vector<QuadraticPolynomial> equation_rows(const ConstraintSystem& sys) {
  std::vector<QuadraticPolynomial> rows;
  for (const auto& e : sys.equations()) rows.push_back(e.poly);
  return rows;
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
  auto worst_of = [&](const std::vector<int>& coords) {
    std::vector<QuadraticPolynomial> fs = fixed;
    for (int v : coords) fs.push_back(coordinate(v));
    double w = 1e300;
    for (const auto& p : points) w = std::min(w, conditioning_of(*ctx.from.system, fs, p));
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
  double best_w = -1;
  for (const auto& c : candidates) {
    const double w = worst_of(c);
    if (w > best_w) {
      best_w = w;
      best = c;
    }
  }
  if (!current.empty()) {
    const double cw = worst_of(current);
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
  return cand;
}

// ---- departure: every change loses a constraint (or a PC is removed), at s = 0.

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
    for (const auto& c : ctx.assignment.changes) {
      if (!c.down() || (c.action == PcChange::Action::Remove) != removals) continue;
      const DepartureProgress d = departure_progress(ctx.scene, c);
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
    const double step = ctx.options.departure_step * ctx.size * p.gradient;
    seg.rows.push_back(moving_row(p.phi, p.start, p.phi, p.start + approximate_rational(dir * step, 1e-3 * step), p.label));
  }
  seg.rows.insert(seg.rows.end(), prep.slices.begin(), prep.slices.end());
  return seg;
}

bool track_departure(const SearchContext& ctx, PreparedDeparture& prep, const std::vector<int>& signs,
                     PathCandidate& out, std::string& reason) {
  if (!prep.approach_tracked) {
    prep.approach_tracked = true;
    prep.approach_ok = track_all(ctx, prep.approach, prep.approach_failure);
  }
  if (!prep.approach_ok) {
    reason = prep.approach_failure;
    return false;
  }
  out = prep.approach;
  out.segments.push_back(departure_segment(ctx, prep, signs));
  const std::vector<double>& q0 = out.tracks.empty() ? ctx.q_start : out.tracks.back().q.back();
  const PathSegment& seg = out.segments.back();
  TrackResult tr = track_segment(ctx.scene, seg, q0, ctx.incidences(seg.holds), seg.end_cf ? &ctx.incidences(*seg.end_cf) : nullptr);
  if (!tr.reached) {
    reason = "departure segment " + std::to_string(out.segments.size() - 1) + ": " + tr.stop_reason;
    return false;
  }
  out.tracks.push_back(std::move(tr));
  return true;
}

int free_sign_rows(const ChangeAssignment& a, const Scene& scene) {
  int free_rows = 0;
  for (const auto& c : a.changes) {
    if (!c.down()) continue;
    for (int dir : departure_progress(scene, c).direction) free_rows += dir == 0;
  }
  return free_rows;
}


}  // namespace transition_detail

using namespace transition_detail;

WitnessCheck recheck_witness(const Scene& scene, const StateAnchor& from, const ContactFormation& to_cf,
                             const WitnessPath& path) {
  WitnessCheck out;
  auto fail = [&](std::string why) {
    out.failure = std::move(why);
    return out;
  };
  if (path.segments.empty()) return fail("no segments");
  StartKnowledge start;
  if (from.certificate->kind == StateCertificate::Kind::Exact) {
    std::vector<Rational> point;
    for (const auto& p : from.certificate->exact_vertices) {
      point.push_back(p.x);
      point.push_back(p.y);
    }
    for (const auto& row : path.segments[0].segment.rows) {
      if (row.p0.evaluate_exact(point) != 0) return fail("segment 0: the exact start is not a zero of G(., 0)");
    }
    start.point = point;
  } else {
    // G(., 0) must be state i's own system.
    SquareSystem own = make_square(*from.system, from.certificate->slices);
    const PathSegment& first = path.segments[0].segment;
    if (first.rows.size() != own.size()) return fail("segment 0: G(., 0) is not the state's system");
    // The same rows, in any order (a permutation is the same system).
    std::vector<std::string> rows_at_0, own_rows;
    for (const auto& r : first.rows) rows_at_0.push_back(r.p0.to_string());
    for (const auto& r : own.rows) own_rows.push_back(r.to_string());
    std::sort(rows_at_0.begin(), rows_at_0.end());
    std::sort(own_rows.begin(), own_rows.end());
    if (rows_at_0 != own_rows) return fail("segment 0: G(., 0) is not the state's system");
    start.box = from.certificate->box;
    start.box_has_unique_zero = true;
  }
  for (std::size_t k = 0; k < path.segments.size(); ++k) {
    const CertifiedSegment& cs = path.segments[k];
    const std::string where = "segment " + std::to_string(k);
    if (k > 0 && cs.segment.kind != PathSegment::Kind::Departure) {
      // The system at the junction is the same set of rows on both sides.
      const PathSegment& prev = path.segments[k - 1].segment;
      if (prev.rows.size() != cs.segment.rows.size()) return fail(where + ": rows do not continue the previous segment");
      std::vector<std::string> ends, starts;
      for (const auto& r : prev.rows) ends.push_back(r.p1.to_string());
      for (const auto& r : cs.segment.rows) starts.push_back(r.p0.to_string());
      std::sort(ends.begin(), ends.end());
      std::sort(starts.begin(), starts.end());
      if (ends != starts) return fail(where + ": its rows at s = 0 are not the previous segment's rows at s = 1");
    }
    const IncidenceStructure holds(scene, cs.segment.holds);
    std::optional<IncidenceStructure> end;
    if (cs.segment.end_cf) end.emplace(scene, *cs.segment.end_cf);
    const std::optional<std::vector<ExactPoint>> exact_start = exact_departure_start(cs.segment, start);
    double s_expected = 0;
    for (std::size_t p = 0; p < cs.pieces.size(); ++p) {
      const std::string pw = where + " piece " + std::to_string(p);
      CertifiedPiece piece = cs.pieces[p];
      const Tube& tube = piece.tube;
      if (tube.s_lo != s_expected || !(tube.s_hi > tube.s_lo) || tube.s_hi > 1) {
        return fail(pw + ": pieces do not cover [0, 1] in order");
      }
      const std::optional<std::vector<double>> Y = tube_preconditioner(cs.segment, tube);
      if (!Y) return fail(pw + ": G_q is singular at the tube's centre");
      ParametricResult pr = parametric_krawczyk(cs.segment, tube, *Y, piece.precision_bits);
      if (!pr.passed) return fail(pw + ": parametric Krawczyk test fails");
      // The stored image must hold K; chaining then uses the stored image.
      if (!box_inside(pr.image, piece.image)) return fail(pw + ": the stored enclosure does not hold K");
      if (!chains_into(start, tube, piece.image)) return fail(pw + ": does not chain with what precedes it");
      std::string problem = classify_piece(scene, cs.segment, holds, end ? &*end : nullptr, *Y, piece, /*check_stored_velocity=*/true,
                                           exact_start ? &*exact_start : nullptr);
      if (!problem.empty()) return fail(pw + ": " + problem);
      start = StartKnowledge{std::nullopt, std::nullopt, false, enclosure_at(tube, piece.image, tube.s_hi)};
      s_expected = tube.s_hi;
    }
    if (s_expected != 1) return fail(where + ": pieces end before s = 1");
    const Tube& last_tube = cs.pieces.back().tube;
    if (cs.end_tightened) {
      if (!point_krawczyk_at_one(cs.segment, last_tube, cs.end_box, cs.end_centre)) {
        return fail(where + ": the tightened end box fails");
      }
      start = StartKnowledge{std::nullopt, cs.end_box, true, std::nullopt};
    } else {
      start = StartKnowledge{std::nullopt, start.enclosure->exact(), false, std::nullopt};
    }
  }
  const PathSegment& last = path.segments.back().segment;
  const ContactFormation cf_end = last.end_side > 0 ? *last.end_cf : last.holds;
  if (cf_end != to_cf) return fail("the path ends in " + to_string(cf_end) + ", not " + to_string(to_cf));
  // q(1) must lie in the endpoint box: the final enclosure lies inside it, or
  // the endpoint is a small unique-zero box of G(., 1) inside the last tube.
  if (path.endpoint_tightened) {
    if (!point_krawczyk_at_one(last, path.segments.back().pieces.back().tube, path.endpoint, path.endpoint_centre)) {
      return fail("the tightened endpoint box fails");
    }
  } else if (!box_inside(*start.box, path.endpoint)) {
    return fail("the endpoint box does not hold the path's end");
  }
  BoxClassification bc = classify_box_double(scene, IncidenceStructure(scene, cf_end), path.endpoint);
  if (!bc.classification.decided || bc.classification.cf != cf_end || !bc.classification.free) {
    return fail("the endpoint is not a certified configuration of " + to_string(cf_end));
  }
  out.ok = true;
  return out;
}

namespace {

std::optional<TransitionOutcome> certify_attempt(const SearchContext& ctx, Attempt& attempt, std::size_t& level,
                                                 VariantTally& tally, std::string& why,
                                                 std::optional<PathCandidate>& failed_path);

// One search variant: build and track its candidate path; certify it
// (certified mode), rebuilding it finer when that fails. nullopt when nothing
// tracked (`why` says what stopped it); else a valid or uncertified outcome
// (the first failure's, its path in `failed_path`). Tallied per variant family.
std::optional<TransitionOutcome> run_attempt(const SearchContext& ctx, Attempt& attempt, std::string& why,
                                             std::optional<PathCandidate>& failed_path) {
  static const bool debug_variants = std::getenv("CSGEN_DEBUG_VARIANTS") != nullptr;
  VariantTally& tally = transition_stats().variants[variant_family(attempt.variant)];
  ++tally.tried;
  std::optional<TransitionOutcome> failed;  // the first candidate that tracked but did not certify
  for (std::size_t level = 0; level < attempt.levels; ++level) {
    std::optional<PathCandidate> path;
    std::optional<TransitionOutcome> o = certify_attempt(ctx, attempt, level, tally, why, path);
    if (!o) break;
    if (o->status == TransitionOutcome::Status::Valid) return o;
    // Only a failed Krawczyk test (a singular point of the slices, which a
    // finer subdivision re-chooses) is worth a rebuild: a grazing contact
    // stays grazing (measured: retrying those cost 30 % of the paper run).
    const bool singular = o->reason.find("parametric Krawczyk failed") != std::string::npos;
    if (!failed) {
      failed = std::move(o);
      failed_path = std::move(path);
    }
    if (!singular) break;
  }
  if (debug_variants && failed) std::fprintf(stderr, "  variant %s: %s\n", attempt.variant.c_str(), failed->reason.c_str());
  return failed;
}

// One build (from subdivision `level` on), track and certification.
std::optional<TransitionOutcome> certify_attempt(const SearchContext& ctx, Attempt& attempt, std::size_t& level,
                                                 VariantTally& tally, std::string& why,
                                                 std::optional<PathCandidate>& failed_path) {
  static const bool debug_variants = std::getenv("CSGEN_DEBUG_VARIANTS") != nullptr;
  TransitionStats& stats = transition_stats();
  const auto t_search = std::chrono::steady_clock::now();
  std::optional<PathCandidate> cand = attempt.build(why, level);
  const double searched = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_search).count();
  stats.seconds_search += searched;
  tally.seconds += searched;
  if (debug_variants) std::fprintf(stderr, "  variant %s (level %zu): %s\n", attempt.variant.c_str(), level, cand ? "tracked" : why.c_str());
  if (!cand) return std::nullopt;
  ++tally.tracked;
  TransitionOutcome o;
  o.assignment = ctx.assignment;
  o.variant = cand->variant;
  o.endpoint_float = cand->tracks.back().q.back();
  for (const auto& tr : cand->tracks)
    for (const auto& q : tr.q) o.samples.push_back(q);
  if (!ctx.options.certify) {
    ++tally.valid;
    o.status = TransitionOutcome::Status::Valid;
    o.reason = "numeric motion found (float-only, not certified)";
    return o;
  }
  const auto t_cert = std::chrono::steady_clock::now();
  CertifyPathResult cp = certify_path(ctx.scene, ctx.from, ctx.sys_j, *cand, kSearchDepth);
  const double certified = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cert).count();
  stats.seconds_certify += certified;
  tally.seconds += certified;
  stats.pieces += cp.pieces;
  stats.segments += long(cand->segments.size());
  o.pieces = cp.pieces;
  o.mpfi_pieces = cp.mpfi_pieces;
  if (cp.ok) {
    ++tally.valid;
    o.status = TransitionOutcome::Status::Valid;
    o.reason = "certified witness path (" + attempt.variant + ")";
    cp.path.samples = o.samples;
    o.path = std::move(cp.path);
    return o;
  }
  o.status = TransitionOutcome::Status::Uncertified;
  o.reason = "numeric motion found (" + attempt.variant + "), certification failed: " + cp.reason;
  failed_path = std::move(cand);
  return o;
}

// The uncertified outcome's path once more with pieces down to
// kGrazingDepth, when what failed was an undecided predicate.
bool certify_grazing(const Scene& scene, const StateAnchor& from, const ConstraintSystem& sys_j, const PathCandidate& path,
                     TransitionOutcome& o) {
  if (o.reason.find("undecided:") == std::string::npos) return false;
  TransitionStats& stats = transition_stats();
  const auto t_cert = std::chrono::steady_clock::now();
  CertifyPathResult cp = certify_path(scene, from, sys_j, path, kGrazingDepth);
  const double certified = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cert).count();
  stats.seconds_certify += certified;
  stats.pieces += cp.pieces;
  VariantTally& tally = stats.variants[variant_family(o.variant)];
  tally.seconds += certified;
  if (!cp.ok) return false;
  ++tally.valid;
  o.status = TransitionOutcome::Status::Valid;
  o.reason = "certified witness path (" + o.variant + ", pieces down to 2^-" + std::to_string(kGrazingDepth) + ")";
  o.pieces = cp.pieces;
  o.mpfi_pieces = cp.mpfi_pieces;
  cp.path.samples = o.samples;
  o.path = std::move(cp.path);
  return true;
}

}  // namespace

TransitionOutcome find_transition(const Scene& scene, const StateAnchor& from, const ContactFormation& to_cf,
                                  const TransitionOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  TransitionOutcome out;
  auto finish = [&](TransitionOutcome o) {
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    TransitionStats& st = transition_stats();
    if (o.status == TransitionOutcome::Status::Valid) {
      ++st.valid;
      ++st.found_by_variant[o.variant];
    } else if (o.status == TransitionOutcome::Status::Uncertified) {
      ++st.uncertified;
    } else {
      ++st.rejected;
    }
    return o;
  };
  const ContactFormation& cf_i = from.system->cf();
  std::vector<ChangeAssignment> assignments = change_assignments(scene, cf_i, to_cf);
  if (assignments.empty()) {
    out.reason = to_string(to_cf) + " is not obtained from " + to_string(cf_i) + " by keep/change/remove";
    return finish(out);
  }
  std::optional<TransitionOutcome> uncertified;
  std::optional<PathCandidate> uncertified_path;
  std::string rejection;
  const ConstraintSystem sys_j(scene, to_cf);
  for (const auto& a : assignments) {
    if (a.direction == ChangeAssignment::Direction::Mixed) {
      ++transition_stats().mixed;
      rejection = "mixes changes that gain and lose constraints: the motion passes through another CF";
      continue;
    }
    SearchContext ctx{scene, from, cf_i, to_cf, a, options, sys_j, scene_size(scene), start_configuration(from)};
    if (a.direction == ChangeAssignment::Direction::Arrival) {
      std::string why;
      std::optional<std::vector<std::size_t>> driving = driving_changes(scene, *from.system, sys_j, a, why);
      if (!driving) {
        if (rejection.empty()) rejection = "no motion found; " + why;
        continue;
      }
      if (int(driving->size()) < a.ups()) ctx.driven_cf = with_changes(a, *driving);
      ctx.driving = std::move(*driving);
    }
    // Candidate paths in the search order; each that tracks numerically is
    // certified, and the first certified one is the witness (one that fails
    // certification is kept as the uncertified outcome, and the search goes on).
    std::vector<Attempt> attempts =
        a.direction == ChangeAssignment::Direction::Arrival ? arrival_attempts(ctx) : departure_attempts(ctx);
    std::string first_reason;
    for (auto& attempt : attempts) {
      std::string why;
      std::optional<PathCandidate> path;
      std::optional<TransitionOutcome> o = run_attempt(ctx, attempt, why, path);
      if (!o) {
        if (first_reason.empty()) first_reason = attempt.variant + ": " + why;
        continue;
      }
      if (o->status == TransitionOutcome::Status::Valid) return finish(*o);
      if (!uncertified) {
        uncertified = std::move(*o);
        uncertified_path = std::move(path);
      }
    }
    if (rejection.empty()) rejection = "no motion found; " + first_reason;
  }
  if (uncertified) {
    if (uncertified_path) certify_grazing(scene, from, sys_j, *uncertified_path, *uncertified);
    return finish(*uncertified);
  }
  out.status = TransitionOutcome::Status::Rejected;
  out.reason = rejection;
  if (!assignments.empty()) out.assignment = assignments[0];
  return finish(out);
}

}  // namespace csgen
