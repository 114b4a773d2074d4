// Certification of a candidate path (DESIGN §5): each segment's pieces by
// parametric Krawczyk tests (double, then MPFI), chained from the state's
// certified configuration, every predicate certified over each piece (mean
// value form next to a changing end), the endpoint classified; and the
// re-check of a witness from its data (recheck_witness). The search that
// builds the candidates is in path_candidates.cpp.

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

#include "csgen/motion/newton.h"
#include "small_matrix.h"
#include "csgen/motion/tracking.h"

namespace csgen {
namespace transition_detail {

// ------------------------------------------------------- path certification

// Newton correction of a point on G(., s) and the tangent there.
struct PointOnPath {
  bool ok = false;
  std::vector<double> q, t;
};

PointOnPath point_on(const PathSegment& seg, std::vector<double> q, double s) {
  const std::size_t n = q.size();
  PointOnPath p;
  if (n != seg.size()) return p;
  require_small(n, "point_on");
  double scale = 1;
  for (double v : q) scale = std::max(scale, std::fabs(v));
  // Caller-side buffers on the stack: this runs about a million times a run.
  const auto N = static_cast<Eigen::Index>(n);
  SmallRowMatrix J(N, N);
  SmallVector F(N), dx(N);
  for (int it = 0; it < 12; ++it) {
    evaluate_into(seg, q.data(), s, F.data());
    jacobian_q_into(seg, q.data(), s, J.data());
    Eigen::PartialPivLU<SmallMatrix> lu(J);
    if (!(std::fabs(lu.determinant()) > 0)) return p;
    dx = lu.solve(F);
    for (std::size_t i = 0; i < n; ++i) q[i] -= dx(static_cast<Eigen::Index>(i));
    if (dx.cwiseAbs().maxCoeff() <= 1e-15 * scale) break;
  }
  jacobian_q_into(seg, q.data(), s, J.data());
  derivative_s_into(seg, q.data(), F.data());
  Eigen::PartialPivLU<SmallMatrix> lu(J);
  if (!(std::fabs(lu.determinant()) > 0)) return p;
  dx = -lu.solve(F);
  p.t.assign(dx.data(), dx.data() + n);
  evaluate_into(seg, q.data(), s, F.data());
  double residual = 0;
  for (Eigen::Index i = 0; i < N; ++i) residual = std::max(residual, std::fabs(F(i)));
  p.ok = std::isfinite(max_abs(p.t)) && residual <= 1e-10 * scale * scale;
  p.q = std::move(q);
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
  std::optional<Tube> previous_tube;           // the previous piece's tube: a unique zero in its slice at the shared s
};

// After a piece: where its zero is at s_hi (its enclosure there), and the
// tube whose slice there holds exactly one zero of G(., s_hi).
StartKnowledge after_piece(const Tube& tube, const DoubleBox& image) {
  return StartKnowledge{std::nullopt, std::nullopt, false, enclosure_at(tube, image, tube.s_hi), tube};
}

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
  // The previous enclosure lies in the tube (the common, all-double case);
  // or this tube's enclosure lies in the previous tube's slice, where the
  // zero is unique: the same conclusion, and a thin tube after a fat
  // enclosure need not swallow it (which forced fat tubes down to tiny
  // pieces, then a climb back: a third of all pieces; docs/performance.md).
  if (k.enclosure) {
    if (inside_tube_at(*k.enclosure, tube, tube.s_lo)) return true;
    return k.previous_tube && inside_tube_at(enclosure_at(tube, image, tube.s_lo), *k.previous_tube, tube.s_lo);
  }
  if (k.point) return tube_at_exact(tube, rational_from_double(tube.s_lo)).contains(*k.point);
  if (!k.box) return false;
  // The incoming box lies in the tube; or the tube's enclosure lies in a
  // box with a unique zero of the same system: the same conclusion.
  if (box_inside_tube_at(*k.box, tube, tube.s_lo)) return true;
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

// A radius rounded up to three significant bits. (Kept binary: radii
// rounded to two significant decimal digits, up or to nearest, were 30 %
// shorter in the file but cost 1.6-4 % more pieces on the paper's example.)
double short_radius(double r) { return short_outward(r, +1, 3); }

// q'(s) over the part [a, b] of a piece next to the changing end: the
// part's own enclosure, over its hull (narrower than the piece's, and its
// G_q varies less, so it exists where the piece's may not), within the
// piece's where that exists. The mean value form on a part needs q' there
// only: p(q(s)) = p'(xi) (s - end) with xi between s and the end, which
// the part reaching the end holds.
std::optional<DoubleBox> part_velocity(const PathSegment& seg, const CertifiedPiece& piece, double a, double b,
                                       const std::vector<double>& Y) {
  if (a == piece.tube.s_lo && b == piece.tube.s_hi) return piece.velocity;
  std::optional<DoubleBox> v = derivative_enclosure(seg, tube_hull(piece.tube, a, b), a, b, Y);
  if (!v || !piece.velocity) return v ? v : piece.velocity;
  for (std::size_t i = 0; i < v->size(); ++i) {
    v->lo[i] = std::max(v->lo[i], piece.velocity->lo[i]);
    v->hi[i] = std::min(v->hi[i], piece.velocity->hi[i]);
    if (!(v->lo[i] <= v->hi[i])) return piece.velocity;  // (both hold q'(s): not for a true path)
  }
  return v;
}

// The part s in [a, b] of a tube as centre + (s - s_mid) tangent +- radius.
TubePart tube_part(const Tube& tube, double a, double b) {
  TubePart part;
  const std::size_t n = tube.size();
  for (DoubleBox* box : {&part.centre, &part.tangent}) {
    box->lo.resize(n);
    box->hi.resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    line_number_bounds(tube.centre, tube.centre_places, i, part.centre.lo[i], part.centre.hi[i]);
    line_number_bounds(tube.tangent, tube.tangent_places, i, part.tangent.lo[i], part.tangent.hi[i]);
  }
  part.radius = tube.radius;
  part.sigma_lo = a - tube.s_mid();  // (dyadic: exact)
  part.sigma_hi = b - tube.s_mid();
  return part;
}

// The classification of a piece's part, s in [a, b]: over its hull, where
// that is undecided over its tube (first-order forms in s), and where that
// is undecided too, over its halves the same way, `splits` times at most
// (the checker does the same: proofs/src/verify.cpp classify_tube). The mean
// value form on the parts that reach the changing end, each with its own
// q'(s) enclosure; where a part has none, its halves are tried.
constexpr int kClassificationSplits = 3;
std::string classify_part(const Scene& scene, const PathSegment& seg, const IncidenceStructure& holds,
                          const IncidenceStructure* end, const std::vector<double>& Y, CertifiedPiece& piece, double a,
                          double b, const std::vector<ExactPoint>* exact_end, int splits) {
  auto halves = [&] {
    const double m = 0.5 * (a + b);  // dyadic: exact
    std::string left = classify_part(scene, seg, holds, end, Y, piece, a, m, exact_end, splits - 1);
    return left.empty() ? classify_part(scene, seg, holds, end, Y, piece, m, b, exact_end, splits - 1) : left;
  };
  const DoubleBox hull = tube_hull(piece.tube, a, b);
  const bool reaches_end = end && (seg.end_side > 0 ? b == 1 : a == 0);
  std::optional<DoubleBox> velocity;
  if (reaches_end) {
    velocity = part_velocity(seg, piece, a, b, Y);
    if (!velocity) return splits == 0 ? "no derivative enclosure next to the changing end" : halves();
  }
  BoxClassification bc = reaches_end
                             ? classify_piece_near_end(scene, holds, hull, *end, *velocity, seg.end_side, exact_end)
                             : classify_piece_box(scene, holds, hull);
  if (!bc.classification.decided) {
    // The part's tube, its coordinates as first-order forms in s: decides
    // most of what its hull box leaves open (a link turning past A's vertex),
    // before the part is split.
    const TubePart part = tube_part(piece.tube, a, b);
    bc = reaches_end ? classify_tube_part_near_end(scene, holds, part, *end, *velocity, seg.end_side, exact_end)
                     : classify_tube_part(scene, holds, part);
  }
  const Classification& c = bc.classification;
  if (!c.decided) return splits == 0 ? "undecided: " + c.undecided_at : halves();
  if (!c.free) return "not free: " + describe(c.violations[0], scene);
  if (c.cf != seg.holds) return "CF " + to_string(c.cf) + " instead of " + to_string(seg.holds);
  piece.predicates.from_equations += bc.tally.from_equations;
  piece.predicates.interval += bc.tally.interval;
  piece.predicates.mean_value += bc.tally.mean_value;
  return {};
}

// Classification of a piece: the segment's CF over the whole piece (mean
// value form next to a changing end), and freeness. The whole piece's
// velocity enclosure, where it exists, is computed and kept (generation) or
// recomputed and checked against a kept one (re-checking); its parts next
// to the end narrow it.
std::string classify_piece(const Scene& scene, const PathSegment& seg, const IncidenceStructure& holds,
                           const IncidenceStructure* end, const std::vector<double>& Y,
                           CertifiedPiece& piece, bool check_stored_velocity = false,
                           const std::vector<ExactPoint>* exact_end = nullptr) {
  const bool near_end = end && piece_touches_end(seg, piece.tube);
  if (near_end) {
    std::optional<DoubleBox> v = derivative_enclosure(seg, tube_hull(piece.tube), piece.tube.s_lo, piece.tube.s_hi, Y);
    if (check_stored_velocity && piece.velocity && (!v || !box_inside(*v, *piece.velocity)))
      return "the stored derivative enclosure does not hold q'(s)";
    piece.velocity = v ? std::optional<DoubleBox>(short_outward(*v)) : std::nullopt;
  }
  return classify_part(scene, seg, holds, near_end ? end : nullptr, Y, piece, piece.tube.s_lo, piece.tube.s_hi, exact_end,
                       kClassificationSplits);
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
  std::vector<Rational> c;
  for (double rel : relative_radii) {
    // (Short decimals: half of a witness's end boxes' characters.)
    Box small = Box::short_around(p.q, rel * scale, &c);
    if (box_inside_tube_at(small, last, 1.0) && krawczyk_test_double(g1, small, c, *Y).passed && accept(small)) {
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
  if (!box_inside_tube_at(box, last, 1.0)) return false;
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

// The tube of a piece [s_a, s_b]: its centre line the secant through the
// path's points at both ends (so consecutive pieces meet on the path), its
// radius covering the path's deviation from the secant (measured at the
// middle) and, when given, the incoming enclosure at s_a. Returns whether
// the tube is too fat: a radius above `fat` times the scale (thin tubes
// keep enclosures, and the predicates over them, tight: a path that strays
// further from its secant gets shorter pieces instead).
bool size_tube(const std::vector<double>& qa, const std::vector<double>& qb, const std::vector<double>& qm, double s_a,
               double s_b, const DoubleBox* before, double scale, double fat, Tube& tube) {
  tube = Tube{};
  tube.s_lo = s_a;
  tube.s_hi = s_b;
  const double sm = 0.5 * (s_a + s_b);
  auto radius_needed = [&](std::size_t i, double c, double t) {
    double need = 3 * std::fabs(qm[i] - c) + 1e-9 * scale;
    if (before) {
      const double line_a = c + (s_a - sm) * t;
      need = std::max(need, 1.5 * std::max(line_a - before->lo[i], before->hi[i] - line_a));
    }
    return need;
  };
  bool too_fat = false;
  tube.centre_places.reserve(qa.size());
  tube.tangent_places.reserve(qa.size());
  for (std::size_t i = 0; i < qa.size(); ++i) {
    double c = 0.5 * (qa[i] + qb[i]);
    double t = (qb[i] - qa[i]) / (s_b - s_a);
    // Round the centre line to a decimal grid of at most a thousandth of
    // the tube's radius: it moves by a negligible fraction of the tube, and
    // the certificate's numbers get short ("3.3589261870", where a double
    // on a binary grid took "14426478123/4294967296"). Where no short
    // decimal fits (a huge coordinate, a tiny tube), a binary grid 2^-12
    // of the radius as before.
    const double rough = radius_needed(i, c, t);
    const int pc = decimal_places_for_grid(rough / 1000), pt = decimal_places_for_grid(rough / (s_b - s_a) / 1000);
    const std::optional<double> cd = round_to_decimal(c, pc), td = round_to_decimal(t, pt);
    c = cd ? *cd : round_to_grid(c, std::ilogb(rough) - 12);
    t = td ? *td : round_to_grid(t, std::ilogb(rough / (s_b - s_a)) - 12);
    tube.centre_places.push_back(static_cast<signed char>(cd ? pc : -1));
    tube.tangent_places.push_back(static_cast<signed char>(td ? pt : -1));
    tube.centre.push_back(c);
    tube.tangent.push_back(t);
    tube.radius.push_back(short_radius(radius_needed(i, c, t)));
    too_fat = too_fat || tube.radius.back() > fat * scale;
  }
  return too_fat;
}

// (path_certification.h) A halving that still reaches 1 would try the same
// piece again: the same tube, the same tests (5 % of the paper example's
// tries did).
double shorter_step(double h, double span, double h_min) {
  h /= 2;
  while (h >= span && h > h_min) h /= 2;
  return h;
}

SegmentCertification certify_segment(const Scene& scene, const PathStructures& structures, const PathSegment& seg,
                                     const TrackResult& track, const StartKnowledge& start, int depth, double fat) {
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
  // s values are dyadic rationals with at most depth + 1 bits (depth <= 30):
  // every sum and half below is exact in double.
  double s_a = 0;
  // The whole segment first: most segments are short and smooth (a switch of
  // slices, a slide to an edge's end), and one piece where [0, 1/2] and
  // [1/2, 1] used to be two (paper's example: 34 473 -> 29 253 pieces, the
  // same certification time; docs/performance.md).
  double h = 1.0;
  const double h_min = std::ldexp(1.0, -depth);
  double end_span = 4.0;  // the span of the last attempt of a piece up to s = 1
  StartKnowledge incoming = start;
  // Rough bounds of the incoming zero (sizing tubes), updated as it moves on.
  std::optional<DoubleBox> before = incoming_bounds(incoming);
  // The parametric test on `tube` (the piece [a, b], middle m, after
  // `from`), widened once where it failed (epsilon-inflation); whether the
  // piece chains on. Where a test fails or does not chain, out.reason says
  // so (also when the widened tube then passes).
  ParametricResult pr;
  bool reason_set = false;  // krawczyk_tries set out.reason
  auto krawczyk_tries = [&](Tube& tube, const std::vector<double>& Y, double a, double b, double m,
                            const StartKnowledge& from, bool log) {
    for (int inflate = 0; inflate < 2; ++inflate) {
      // MPFI only where double rounding can matter: tubes thinner than
      // 1e-11 of the scene (rounding errors of G are ~1e-16 of scale^2).
      double thinnest = INFINITY;
      for (double r : tube.radius) thinnest = std::min(thinnest, r);
      pr = parametric_with_fallback(seg, tube, Y, /*escalate=*/thinnest < 1e-11 * scale);
      bool chains = false;
      if (pr.passed) {
        pr.image = short_outward(pr.image, &tube.radius);  // stored as the piece's enclosure
        chains = chains_into(from, tube, pr.image);
        if (!chains) {
          out.reason = "pieces do not chain near s = " + std::to_string(a);
          reason_set = true;
        }
      } else {
        out.reason = "parametric Krawczyk failed near s = " + std::to_string(m);
        reason_set = true;
      }
      if (log) {
        std::fprintf(stderr, "piece [%.9g, %.9g] krawczyk %d (%d bits) chain %d contraction %g fail %d R0 %g\n", a, b,
                     pr.passed, pr.precision_bits, chains, pr.contraction, pr.failing_component, tube.radius[0]);
      }
      if (chains) return true;
      for (std::size_t i = 0; i < n; ++i) {
        double need = 2 * tube.radius[i];
        if (!pr.image.lo.empty()) need = std::max(need, 2 * std::max(-pr.image.lo[i], pr.image.hi[i]));
        tube.radius[i] = short_radius(need);
      }
    }
    return false;
  };
  // A failed classification as a segment's reason.
  auto classification_reason = [](const std::string& problem, double a, double b) {
    return problem + " on s in [" + std::to_string(a) + ", " + std::to_string(b) + "]";
  };
  // The predicates over `tube`, into `piece`: the problem, or empty.
  auto classify_tube = [&](const Tube& tube, const std::vector<double>& Y, CertifiedPiece& piece) {
    piece = CertifiedPiece{tube, 53, {}, std::nullopt, {}};
    return classify_piece(scene, seg, holds, end, Y, piece, false, exact_start ? &*exact_start : nullptr);
  };
  // The try that set out.reason, when its classification failed before
  // the test ran. Callers read a failed segment's reason (a failed test is
  // worth a finer rebuild, an undecided predicate a deeper try), so where
  // the segment fails that try's test is run after all, and the reason is
  // what the test-first order gave: the test's failure, or the
  // classification of the tube it passed on.
  struct UntestedTry {
    Tube tube;
    std::vector<double> Y;
    double a, b, m;
    std::optional<StartKnowledge> from;  // (set once a piece was accepted after it)
  };
  std::optional<UntestedTry> untested;
  auto reason_as_tested = [&] {
    if (!untested) return;
    UntestedTry& t = *untested;
    if (krawczyk_tries(t.tube, t.Y, t.a, t.b, t.m, t.from ? *t.from : incoming, false)) {
      CertifiedPiece p;
      const std::string problem = classify_tube(t.tube, t.Y, p);
      if (!problem.empty()) out.reason = classification_reason(problem, t.a, t.b);
    }
    untested.reset();
  };
  while (s_a < 1) {
    if (h < h_min) {
      reason_as_tested();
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
      untested.reset();
      if (debug) std::fprintf(stderr, "piece [%.9g, %.9g] newton lost\n", s_a, s_b);
      h = shorter_step(h, s_b - s_a, h_min);
      continue;
    }
    // After a piece, the tube first tries to swallow the previous piece's
    // enclosure; where that makes it too fat, it is sized by the path alone
    // and chains the other way (chains_into).
    Tube tube;
    bool too_fat = size_tube(pa.q, pb.q, mid.q, s_a, s_b, before ? &*before : nullptr, scale, fat, tube);
    if (too_fat && before && incoming.previous_tube) too_fat = size_tube(pa.q, pb.q, mid.q, s_a, s_b, nullptr, scale, fat, tube);
    if (too_fat && h > h_min) {
      if (debug) std::fprintf(stderr, "piece [%.9g, %.9g] too fat\n", s_a, s_b);
      h = shorter_step(h, s_b - s_a, h_min);
      continue;
    }
    std::optional<std::vector<double>> Y = tube_preconditioner(seg, tube);
    if (!Y) {
      out.reason = "singular segment system near s = " + std::to_string(sm);
      return out;
    }
    // Most tries that fail, fail in the predicates (30 420 of 43 000 on the
    // paper's example, at the contacts that change or nearly touch), which
    // need the tube only: they go first. Where a failed classification may
    // lead to a try up to s = 1 (below), the test goes first as it did,
    // since its outcome decides that. (A widened tube's hull holds the
    // tube's, so its classification fails where the tube's does: the pieces
    // are those of the test-first order.)
    const bool may_try_to_end = seg.end_side > 0 && s_b < 1 && 1 - s_a <= end_span / 4;
    CertifiedPiece piece;
    std::string problem;
    bool passed = false;
    reason_set = false;
    if (may_try_to_end) {
      passed = krawczyk_tries(tube, *Y, s_a, s_b, sm, incoming, debug);
      if (passed) problem = classify_tube(tube, *Y, piece);
    } else {
      problem = classify_tube(tube, *Y, piece);
      if (problem.empty()) {
        const std::vector<double> radius = tube.radius;
        passed = krawczyk_tries(tube, *Y, s_a, s_b, sm, incoming, debug);
        if (passed && tube.radius != radius) problem = classify_tube(tube, *Y, piece);
      }
    }
    if (reason_set) untested.reset();  // (a newer reason, the test-first order's too)
    if (problem.empty() && !passed) {
      h = shorter_step(h, s_b - s_a, h_min);
      continue;
    }
    if (!problem.empty() && may_try_to_end) {
      // Near an arrival's end the predicates that vanish there are tiny but
      // certified only by the mean value form on the piece that reaches the
      // end: try one piece from here to s = 1 (again each time the
      // remaining span has shrunk fourfold).
      end_span = 1 - s_a;
      if (debug) std::fprintf(stderr, "piece [%.9g, %.9g] end retry: %s\n", s_a, s_b, problem.c_str());
      h = end_span;
      continue;
    }
    if (!problem.empty()) {
      if (debug) std::fprintf(stderr, "piece [%.9g, %.9g] classification: %s\n", s_a, s_b, problem.c_str());
      out.reason = classification_reason(problem, s_a, s_b);
      // Untested only where the classification of the tube as sized failed
      // (after a widening, the test has run and its classification is the
      // test-first order's).
      if (passed) untested.reset();
      else untested = UntestedTry{std::move(tube), std::move(*Y), s_a, s_b, sm, std::nullopt};
      h = shorter_step(h, s_b - s_a, h_min);
      continue;
    }
    piece.precision_bits = pr.precision_bits;
    piece.image = pr.image;
    if (debug) std::fprintf(stderr, "piece [%.9g, %.9g] accepted\n", s_a, s_b);
    if (untested && !untested->from) untested->from = std::move(incoming);  // (what it chained from)
    incoming = after_piece(tube, pr.image);
    before = incoming.enclosure;
    out.certified.pieces.push_back(std::move(piece));
    points.erase(points.begin(), points.lower_bound(s_b));
    s_a = s_b;
    // Double the step after every accepted piece: a path that needed tiny
    // pieces at one spot (a fat enclosure to absorb, a near contact) gets
    // back to its natural length in a few pieces. (Doubling only after two
    // successes in a row cost two pieces per level: 28 pieces to climb from
    // 2^-16 to 2^-2; measured, docs/performance.md.)
    h = std::min(2 * h, 1.0);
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


std::vector<Rational> exact_coordinates(const StateCertificate& c) {
  std::vector<Rational> q;
  for (const auto& p : c.exact_vertices) {
    q.push_back(p.x);
    q.push_back(p.y);
  }
  return q;
}

CertifyPathResult certify_path(const Scene& scene, const StateAnchor& from, const ConstraintSystem& sys_j,
                               const PathCandidate& cand, int depth) {
  const PathStructures structures{*from.system, sys_j};
  CertifyPathResult out;
  StartKnowledge start;
  if (from.certificate->kind == StateCertificate::Kind::Exact) {
    const std::vector<Rational> point = exact_coordinates(*from.certificate);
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
  static const bool debug = std::getenv("CSGEN_DEBUG_PIECES") != nullptr;
  if (debug) std::fprintf(stderr, "path %s -> %s\n", to_string(from.system->cf()).c_str(), to_string(sys_j.cf()).c_str());
  for (std::size_t k = 0; k < cand.segments.size(); ++k) {
    // Tubes up to 1e-2 of the scale first (a fifth fewer pieces); where a
    // segment fails so (0.15 % of the paper example's paths, never the
    // other way round: docs/performance.md), again with tubes up to 1e-3.
    SegmentCertification sc = certify_segment(scene, structures, cand.segments[k], cand.tracks[k], start, depth, 1e-2);
    if (!sc.ok) sc = certify_segment(scene, structures, cand.segments[k], cand.tracks[k], start, depth, 1e-3);
    if (!sc.ok) {
      out.reason = to_string(cand.segments[k].kind) + " segment " + std::to_string(k) + ": " + sc.reason;
      if (debug) std::fprintf(stderr, "path failed: %s\n", out.reason.c_str());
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
    start = StartKnowledge{std::nullopt, sc.end_enclosure, sc.end_tightened, std::nullopt, std::nullopt};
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
    const std::vector<Rational> point = exact_coordinates(*from.certificate);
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
      start = after_piece(tube, piece.image);
      s_expected = tube.s_hi;
    }
    if (s_expected != 1) return fail(where + ": pieces end before s = 1");
    const Tube& last_tube = cs.pieces.back().tube;
    if (cs.end_tightened) {
      if (!point_krawczyk_at_one(cs.segment, last_tube, cs.end_box, cs.end_centre)) {
        return fail(where + ": the tightened end box fails");
      }
      start = StartKnowledge{std::nullopt, cs.end_box, true, std::nullopt, std::nullopt};
    } else {
      start = StartKnowledge{std::nullopt, start.enclosure->exact(), false, std::nullopt, std::nullopt};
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

}  // namespace csgen
