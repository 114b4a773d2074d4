// Certified CF-compliant paths between two certified configurations of one
// CF (DESIGN §6 regions): the representatives they join are one region.
//
// The path is built as an approach within the CF (path_candidates.cpp's
// waypoint following), then its slices are switched to b's own and moved to
// b's values, so that G(., 1) is b's square system; it is certified like
// any witness (path_certification.cpp). Its end is b's configuration when
// b's Krawczyk box lies in the last tube at s = 1 (that tube holds one zero
// of G(., 1), and b's box holds b's), or the end enclosure lies in b's box
// (which holds one zero); for an exact b, when b's point is a zero of every
// row at s = 1 inside that tube.

#include <cmath>
#include <random>

#include "csgen/motion/newton.h"
#include "csgen/motion/tracking.h"
#include "path_certification.h"

namespace csgen {

using namespace transition_detail;

namespace {

// The path's end is b's certified configuration (see the file comment).
bool ends_at(const WitnessPath& path, const StateAnchor& b) {
  const CertifiedSegment& last = path.segments.back();
  const Box tube1 = tube_at_exact(last.pieces.back().tube, Rational(1));
  if (b.certificate->kind == StateCertificate::Kind::Exact) {
    const std::vector<Rational> p = exact_coordinates(*b.certificate);
    for (const auto& row : last.segment.rows)
      if (row.p1.evaluate_exact(p) != 0) return false;
    return tube1.contains(p);
  }
  return box_inside(b.certificate->box, tube1) || box_inside(last.end_box, b.certificate->box);
}

// Candidate join paths through the route's points: `segments` approach
// segments, then b's slices switched in and moved to b's values.
std::optional<PathCandidate> join_candidate(const SearchContext& ctx, const StateAnchor& b,
                                            const std::vector<std::vector<double>>& route, std::size_t segments,
                                            std::string& why) {
  PathCandidate cand;
  cand.variant = "join";
  std::vector<std::vector<double>> waypoints;
  for (std::size_t i : subsample(route.size(), std::min(segments, route.size()))) waypoints.push_back(route[i]);
  if (waypoints.empty()) waypoints.push_back(ctx.q_start);
  SliceSet current = initial_slices(ctx);
  if (!follow_waypoints(ctx, current, 0, ctx.q_start, waypoints, nullptr, PathSegment::Kind::Approach, cand.segments, why))
    return std::nullopt;
  const std::vector<double>& here = waypoints.back();
  std::vector<Rational> target_values(current.size());
  if (b.certificate->kind == StateCertificate::Kind::Box) {
    SliceSet target;
    for (const auto& sl : b.certificate->slices) {
      if (sl.kind != Slice::Kind::Linear || sl.variable < 0) {
        why = "the representative's slices are not coordinates";
        return std::nullopt;
      }
      target.f.push_back(coordinate(sl.variable));
      target.label.push_back(sl.label);
      target.value.push_back(sl.value);
    }
    if (!switch_slices(ctx, current, target, here, cand.segments)) {
      why = "no regular switch to the representative's slices";
      return std::nullopt;
    }
    // Each current row is now +-one of b's slice functions.
    for (std::size_t m = 0; m < current.size(); ++m) {
      bool found = false;
      for (std::size_t k = 0; k < target.size() && !found; ++k) {
        if (current.f[m] == target.f[k]) target_values[m] = target.value[k], found = true;
        else if (scale(current.f[m], Rational(-1)) == target.f[k]) target_values[m] = -target.value[k], found = true;
      }
      if (!found) {
        why = "the slices did not switch to the representative's";
        return std::nullopt;
      }
    }
  } else {
    const std::vector<Rational> p = exact_coordinates(*b.certificate);
    for (std::size_t m = 0; m < current.size(); ++m) target_values[m] = current.f[m].evaluate_exact(p);
  }
  PathSegment last = base_segment(ctx, PathSegment::Kind::Approach);
  for (std::size_t m = 0; m < current.size(); ++m)
    last.rows.push_back(moving_row(current.f[m], current.value[m], current.f[m], target_values[m], current.label[m]));
  cand.segments.push_back(std::move(last));
  return cand;
}

// A point of the CF's manifold off the straight route from a to b: their
// midpoint moved at random by about `spread`, projected (a link turning
// about a corner of A may have to go the long way round, past the far side
// of its pivot). Only a configuration with the CF will do.
std::optional<std::vector<double>> detour_point(const Scene& scene, const ConstraintSystem& sys, const std::vector<double>& a,
                                                const std::vector<double>& b, double spread, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> x(a.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 * (a[i] + b[i]) + spread * n01(rng);
  std::vector<QuadraticPolynomial> eqs;
  for (const auto& e : sys.equations()) eqs.push_back(e.poly);
  NewtonResult proj = project_onto(eqs, x);
  if (!proj.converged || !check_configuration(scene, sys.incidences(), sys.cf(), proj.q).ok) return std::nullopt;
  return proj.q;
}

// A CF-compliant route from a to b: the straight one, else two routes
// through a detour point (each found the same way, `depth` levels down),
// detours drawn farther out on each try. A turn about a pivot of more than
// half a circle takes two levels. `budget`: straight routes left to try.
std::optional<std::vector<std::vector<double>>> route_between(const Scene& scene, const ConstraintSystem& sys,
                                                              const std::vector<double>& a, const std::vector<double>& b,
                                                              double size, int depth, std::mt19937_64& rng, int& budget,
                                                              bool try_direct = true) {
  if (budget <= 0) return std::nullopt;
  if (try_direct) {
    --budget;
    if (auto direct = compliant_route(scene, sys, a, b, size, 0.01)) return direct;
  }
  if (depth == 0) return std::nullopt;
  double dist = 0;
  for (std::size_t i = 0; i < a.size(); ++i) dist = std::max(dist, std::fabs(b[i] - a[i]));
  for (int attempt = 0; attempt < 4; ++attempt) {
    std::optional<std::vector<double>> mid =
        detour_point(scene, sys, a, b, std::max(dist, 0.1 * size) * std::ldexp(1.0, attempt - 1), rng);
    if (!mid) continue;
    std::optional<std::vector<std::vector<double>>> first = route_between(scene, sys, a, *mid, size, depth - 1, rng, budget);
    if (!first) continue;
    std::optional<std::vector<std::vector<double>>> rest =
        route_between(scene, sys, first->back(), b, size, depth - 1, rng, budget);
    if (!rest) continue;
    first->insert(first->end(), rest->begin(), rest->end());
    return first;
  }
  return std::nullopt;
}

}  // namespace

JoinOutcome join_representatives(const Scene& scene, const StateAnchor& a, const StateAnchor& b, unsigned seed,
                                 int routes, bool certify) {
  JoinOutcome out;
  const ConstraintSystem& sys = *a.system;
  if (b.system->cf() != sys.cf()) {
    out.reason = "the two configurations have different CFs";
    return out;
  }
  const ContactFormation& cf = sys.cf();
  const ChangeAssignment none;
  const TransitionOptions options;
  SearchContext ctx{scene, a, cf, cf, none, options, sys, scene_size(scene), start_configuration(a)};
  const std::vector<double> qb = start_configuration(b);
  std::mt19937_64 rng(seed);
  constexpr int kRouteBudget = 24;  // straight routes per try (two levels of four detours would take up to 73)
  out.reason = "no CF-compliant route found";
  for (int attempt = 0; attempt < routes; ++attempt) {
    // (Each try draws other detours: the first route found may pass too
    // close to a contact to certify.)
    int budget = kRouteBudget;
    std::optional<std::vector<std::vector<double>>> route =
        route_between(scene, sys, ctx.q_start, qb, ctx.size, 2, rng, budget, attempt == 0);
    if (!route) continue;
    for (std::size_t segments : {4, 16}) {
      std::string why;
      std::optional<PathCandidate> cand = join_candidate(ctx, b, *route, segments, why);
      if (!cand || !track_all(ctx, *cand, why)) {
        out.reason = "a route was found but not followed: " + why;
        continue;
      }
      if (!certify) {
        out.joined = true;
        out.reason = "numeric CF-compliant path (not certified)";
        return out;
      }
      CertifyPathResult cp = certify_path(scene, a, sys, *cand, kSearchDepth);
      if (!cp.ok) {
        out.reason = "not certified: " + cp.reason;
        continue;
      }
      if (!ends_at(cp.path, b)) {
        out.reason = "the certified path's end is not shown to be the representative's configuration";
        continue;
      }
      cp.path.samples = drawing_samples(cp.path, 17);
      out.joined = true;
      out.reason = "certified CF-compliant path (" + std::to_string(cp.pieces) + " pieces)";
      out.path = std::move(cp.path);
      return out;
    }
  }
  return out;
}

}  // namespace csgen
