// The transition search's variants, in the order they are tried, and the
// numeric stages they run (held pivots, translations, walks, wiggles).
// Measured per family in stats.search_variants (docs/performance.md).

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>

#include "csgen/motion/state_certificate.h"
#include "transition_search.h"

namespace csgen::transition_detail {
namespace {

// The walk_seed-th CF_i-compliant random walk from state i's start q0 (the
// one formula approach_walk and approach_walks share).
constexpr int kApproachWalks = 4;  // walk seeds 1 to 3 (arrivals), 2 to 4 (departures)
std::vector<double> walk_from_start(const Scene& scene, const ConstraintSystem& sys_i, const std::vector<double>& q0,
                                    unsigned seed, int walk_seed) {
  return random_walk(scene, sys_i, q0, scene_size(scene), 10, 0.04, seed * 7919u + unsigned(walk_seed));
}

// That walk: the caller's, computed once per representative
// (TransitionOptions::approach_walks), or computed here; the same either way.
std::vector<double> approach_walk(const SearchContext& ctx, int walk_seed) {
  const auto* given = ctx.options.approach_walks;
  if (given && walk_seed >= 1 && std::size_t(walk_seed) <= given->size()) return (*given)[std::size_t(walk_seed - 1)];
  return walk_from_start(ctx.scene, *ctx.from.system, ctx.q_start, ctx.options.seed, walk_seed);
}

// The first candidate that tracks among the subdivisions counts[level..];
// `level` is set to the one used. A numeric path of `points` points is
// sampled the same by every count from points - 1 on: no finer level then.
std::optional<PathCandidate> first_that_tracks(const SearchContext& ctx, const std::vector<std::size_t>& counts,
                                               std::size_t points, std::size_t& level, const std::string& name,
                                               std::string& why,
                                               const std::function<std::optional<PathCandidate>(std::size_t)>& make) {
  for (std::size_t l = level; l < counts.size(); ++l) {
    if (l > 0 && points <= counts[l - 1] + 1) {
      if (l == level) why = "no finer subdivision of the numeric path";
      return std::nullopt;
    }
    std::optional<PathCandidate> c = make(counts[l]);
    if (!c) return std::nullopt;
    c->variant = name;
    if (track_all(ctx, *c, why)) {
      level = l;
      return c;
    }
    // (Not stopped early when the end's check fails: a finer subdivision
    // re-chooses the slices and so ends a little elsewhere, and measured on
    // the paper's example and the notch, that rescued 2 and 3 motions.)
  }
  return std::nullopt;
}

// One stage of a numeric search inside CF_i: drive phi to its targets.
struct SeekStage {
  std::vector<QuadraticPolynomial> phi;
  std::vector<Rational> target;
  SeekStyle style;
};

// Every link's direction held, cross(u_k, p(k+1) - pk) with u_k the link's
// direction at q (rounded: a guide for the search, never certified).
std::vector<QuadraticPolynomial> link_directions(const std::vector<double>& q) {
  std::vector<QuadraticPolynomial> rows;
  for (std::size_t k = 0; 2 * k + 3 < q.size(); ++k) {
    rows.push_back(direction_cross_polynomial(exact(q[2 * k + 2] - q[2 * k]), exact(q[2 * k + 3] - q[2 * k + 1]), k, k + 1));
  }
  return rows;
}

// Every joint's turn held, cross(p(k+1) - pk, p(k+2) - p(k+1)) (with the
// lengths fixed, the joint angle): the chain moves as one rigid body.
std::vector<QuadraticPolynomial> joint_turns(std::size_t links) {
  // The same rows for every try with this many links: built once per
  // thread (copies share their terms).
  thread_local std::map<std::size_t, std::vector<QuadraticPolynomial>> built;
  if (auto it = built.find(links); it != built.end()) return it->second;
  std::vector<QuadraticPolynomial>& rows = built[links];
  for (std::size_t k = 0; k + 1 < links; ++k) {
    rows.push_back(orientation_polynomial(AffinePoint::chain_vertex(k + 1),
                                          AffinePoint{AffineForm::variable(x_var(k + 1)) * Rational(2) - AffineForm::variable(x_var(k)),
                                                      AffineForm::variable(y_var(k + 1)) * Rational(2) - AffineForm::variable(y_var(k))},
                                          AffinePoint::chain_vertex(k + 2)));
  }
  return rows;
}

// The stages one after another from q0, as one list of points starting at
// q_start (with q0 after it when a walk moved there first); `last_from` is
// the index where the last stage (the change itself) begins.
std::optional<std::vector<std::vector<double>>> run_stages(const SearchContext& ctx, const std::vector<SeekStage>& stages,
                                                            const std::vector<double>& q0, std::size_t& last_from,
                                                            std::string& why) {
  std::vector<std::vector<double>> pts{ctx.q_start};
  if (q0 != ctx.q_start) pts.push_back(q0);
  for (std::size_t k = 0; k < stages.size(); ++k) {
    last_from = pts.size() - 1;
    NumericPath np = seek_targets(ctx.scene, *ctx.from.system, stages[k].phi, stages[k].target, pts.back(), ctx.size,
                                  stages[k].style);
    if (!np.ok) {
      why = (k + 1 < stages.size() ? "preparation: " : "") + np.reason;
      return std::nullopt;
    }
    for (std::size_t i = 1; i < np.points.size(); ++i) pts.push_back(np.points[i]);
  }
  if (pts.size() < 2) pts.push_back(pts.back());
  return pts;
}

// Arrival: every change gains a constraint. Each variant is a numeric path to
// the targets (after a walk, a preparation, with wiggles or held pivots),
// handed to arrival_candidate with more and more segments until one tracks.
}  // namespace

std::vector<Attempt> arrival_attempts(const SearchContext& ctx) {
  std::vector<ArrivalProgress> progress;
  SeekStage change;
  std::vector<TurnPivot> pivots;
  for (std::size_t k : ctx.driving) {
    const PcChange& c = ctx.assignment.changes[k];
    progress.push_back(arrival_progress(ctx.scene, c));
    change.phi.push_back(progress.back().phi);
    change.target.push_back(progress.back().target);
    if (std::optional<TurnPivot> p = turn_pivot(ctx.scene, c)) pivots.push_back(*p);
  }
  std::vector<Attempt> attempts;
  auto staged = [&](std::string name, std::vector<SeekStage> stages, int walk_seed) {
    attempts.push_back({name,
                        [&ctx, progress, stages, walk_seed, name](std::string& why, std::size_t& level) -> std::optional<PathCandidate> {
                          std::vector<double> q0 = ctx.q_start;
                          if (walk_seed > 0)
                            q0 = approach_walk(ctx, walk_seed);
                          std::size_t last_from = 0;
                          std::optional<std::vector<std::vector<double>>> pts = run_stages(ctx, stages, q0, last_from, why);
                          if (!pts || !arrival_end_is_free(ctx, name, pts->back(), why)) return std::nullopt;
                          const bool long_way = stages.back().style.long_way;
                          return first_that_tracks(ctx, {1, 4, 16, 64}, pts->size(), level, name, why, [&](std::size_t segs) {
                            return arrival_candidate(ctx, *pts, segs, progress, why, long_way, last_from);
                          });
                        },
                        4});
  };
  auto with_style = [&](SeekStyle style) {
    SeekStage s = change;
    s.style = std::move(style);
    return s;
  };
  for (std::size_t hk = 0; hk < ctx.options.hints.size(); ++hk) {
    const std::string name = "reverse-end" + (hk ? "-" + std::to_string(hk + 1) : std::string());
    attempts.push_back({name, [&ctx, progress, change, hk, name](std::string& why, std::size_t& level) -> std::optional<PathCandidate> {
                          std::optional<std::vector<std::vector<double>>> route = compliant_route(ctx, ctx.options.hints[hk]);
                          if (!route) {
                            why = "no CF-compliant route to the reverse end";
                            return std::nullopt;
                          }
                          NumericPath np = seek_targets(ctx.scene, *ctx.from.system, change.phi, change.target,
                                                        route->back(), ctx.size);
                          if (!np.ok) {
                            why = np.reason;
                            return std::nullopt;
                          }
                          std::vector<std::vector<double>> pts{ctx.q_start};
                          for (const auto& p : *route) pts.push_back(p);
                          for (std::size_t k = 1; k < np.points.size(); ++k) pts.push_back(np.points[k]);
                          if (!arrival_end_is_free(ctx, name, pts.back(), why)) return std::nullopt;
                          return first_that_tracks(ctx, {16, 64}, pts.size(), level, name, why, [&](std::size_t segs) {
                            return arrival_candidate(ctx, pts, segs, progress, why);
                          });
                        },
                        2});
  }
  if (!ctx.options.hints.empty()) return attempts;
  staged("direct", {change}, 0);
  if (!ctx.options.try_variants) return attempts;
  const bool random = ctx.options.random_approaches;
  // The order: by motions certified per second of search in the paper
  // example's BFS (stats.search_variants, docs/performance.md), held-pivot
  // turns and translations first (cheap, and what the minimum-norm step
  // most often gets wrong), the sideways wiggles last.
  auto wiggle = [](double amplitude, double frequency, int direction) {
    SeekStyle w;
    w.amplitude = amplitude;
    w.frequency = frequency;
    w.direction = direction;
    return w;
  };
  SeekStyle long_way;
  long_way.long_way = true;
  if (!pivots.empty()) {
    // A turn about a fixed pivot (either way round), and the same after
    // sliding the pivot to the middle of its link or edge with every link's
    // direction held (the part that swings must fit, DESIGN §5's
    // CF-compliant preparation).
    SeekStyle about_pivot;
    SeekStage centre;
    for (const auto& p : pivots) {
      about_pivot.held.push_back(p.where);
      centre.phi.push_back(p.where);
      centre.target.push_back(p.middle);
    }
    centre.style.held = link_directions(ctx.q_start);
    SeekStyle about_pivot_long_way = about_pivot;
    about_pivot_long_way.long_way = true;
    staged("turn-about-pivot-long-way", {with_style(about_pivot_long_way)}, 0);
    staged("turn-about-pivot", {with_style(about_pivot)}, 0);
    if (random) staged("approach-walk", {change}, 1);
    staged("long-way", {with_style(long_way)}, 0);
    staged("centred-pivot-long-way", {centre, with_style(about_pivot_long_way)}, 0);
    staged("centred-pivot", {centre, with_style(about_pivot)}, 0);
  } else {
    // Slides (categories 6, 7) as translations: the minimum-norm step turns
    // the links as it slides, and a free end swings into A on the way.
    SeekStyle translation;
    translation.held = link_directions(ctx.q_start);
    staged("translate", {with_style(translation)}, 0);
    if (random) staged("approach-walk", {change}, 1);
    staged("long-way", {with_style(long_way)}, 0);
  }
  // (A wiggle along the other free direction, and one twice as strong and
  // fast, certified nothing after these on any of the four scenes while
  // costing 7 % of the paper example's time: dropped.)
  if (random) {
    staged("wiggle", {with_style(wiggle(0.5, 1.0, 0))}, 0);
    staged("approach-walk-2", {change}, 2);
    staged("approach-walk-3", {change}, 3);
  }
  if (ctx.scene.chain.links() > 1) {
    SeekStyle rigid;
    rigid.held = joint_turns(ctx.scene.chain.links());
    staged("rigid", {with_style(rigid)}, 0);
  }
  return attempts;
}

namespace {

// Where a departure's approach goes first: the pivot some changes need (the
// link's vertex inside the link, the chain vertex inside the edge), or for
// v-v departures a turn of the links at the pinned vertex that frees the motion.
std::optional<SeekStage> departure_approach(const Scene& scene, const PcChange& c) {
  if (c.action != PcChange::Action::Change) return std::nullopt;
  const Polygon& poly = scene.polygon;
  auto fixed = [&](std::size_t i) { return AffinePoint::fixed(poly.vertex(i).x, poly.vertex(i).y); };
  SeekStage s;
  if (c.category == 2) {
    const std::size_t v = std::size_t(c.to.a.index), k = std::size_t(c.from.b.index);
    s.phi.push_back(dot_polynomial(AffinePoint::chain_vertex(k), fixed(v), AffinePoint::chain_vertex(k + 1)));
    s.target.push_back(scene.chain.length_squared(k) * ratio(7, 16));
  } else if (c.category == 4) {
    const std::size_t e = std::size_t(c.from.a.index), j = std::size_t(c.to.b.index);
    s.phi.push_back(dot_polynomial(fixed(e), AffinePoint::chain_vertex(j), fixed(poly.next(e))));
    s.target.push_back(poly.edge_length_squared(e) * ratio(7, 16));
  } else if (c.category == 5 || c.category == 8) {
    // For 5 (slide into edge e) the link's other end goes well to e's
    // exterior side; for 8 (slide along the link) the link becomes tangent
    // at A's vertex (perpendicular to the bisector).
    const std::size_t a = std::size_t(c.from.a.index), j = std::size_t(c.from.b.index);
    const std::size_t k = c.category == 8 ? std::size_t(c.to.b.index) : (j < scene.chain.links() ? j : j - 1);
    const AffinePoint po = AffinePoint::chain_vertex(j == k ? k + 1 : k);
    auto pt = [&](std::size_t i) { return std::array<double, 2>{to_double(poly.vertex(i).x), to_double(poly.vertex(i).y)}; };
    const double l = to_double(scene.chain.length(k));
    if (c.category == 5) {
      const std::size_t e = std::size_t(c.to.a.index);
      const auto E0 = pt(e), E1 = pt(poly.next(e));
      const double elen = std::hypot(E1[0] - E0[0], E1[1] - E0[1]);
      const int outward = poly.orientation() > 0 ? -1 : 1;
      s.phi.push_back(orientation_polynomial(fixed(e), fixed(poly.next(e)), po));
      s.target.push_back(approximate_rational(outward * 0.7 * elen * l, 1e-6 * elen * l));
    } else {
      auto unit = [](std::array<double, 2> v) {
        const double h = std::hypot(v[0], v[1]);
        return std::array<double, 2>{v[0] / h, v[1] / h};
      };
      const auto A = pt(a);
      const auto u1 = unit({pt(poly.next(a))[0] - A[0], pt(poly.next(a))[1] - A[1]});
      const auto u0 = unit({pt(poly.prev(a))[0] - A[0], pt(poly.prev(a))[1] - A[1]});
      const AffinePoint bis = AffinePoint::fixed(poly.vertex(a).x + approximate_rational(u1[0] + u0[0], 1e-9),
                                                 poly.vertex(a).y + approximate_rational(u1[1] + u0[1], 1e-9));
      s.phi.push_back(dot_polynomial(fixed(a), po, bis));
      s.target.push_back(Rational(0));
    }
  } else {
    return std::nullopt;
  }
  return s;
}

// Departure: every change loses a constraint (or a PC is removed). Each
// variant approaches within CF_i (not at all, to a pivot, by a walk) and then
// leaves; rows that may move either way are tried with every sign.
// A departure leaving CF_i after the approach waypoints, tracked; the
// prepared approach (built and tracked once) shared by every sign.
struct SharedDeparture {
  bool done = false;
  std::optional<PreparedDeparture> prepared;
  std::string reason;  // why it could not be prepared
};
std::optional<PathCandidate> leave_after(const SearchContext& ctx, SharedDeparture& shared,
                                         const std::vector<std::vector<double>>& waypoints, const std::vector<int>& signs,
                                         const std::string& name, std::string& why) {
  if (!shared.done) {
    shared.done = true;
    shared.prepared = prepare_departure(ctx, waypoints, shared.reason);
  }
  if (!shared.prepared) {
    why = shared.reason;
    return std::nullopt;
  }
  PathCandidate c;
  c.variant = name;  // (named before tracking: what fails is counted by family)
  if (!track_departure(ctx, *shared.prepared, signs, c, why)) return std::nullopt;
  c.variant = name;
  return c;
}

// How a departure variant first moves within CF_i.
struct DepartureApproach {
  bool to_pivot = false;  // seek the changes' pivots (departure_approach) first
  bool long_way = false;  // ... the long way round
  enum class Held { Nothing, LinkDirections, JointTurns };
  Held held = Held::Nothing;  // ... as a translation, or moving the chain rigidly
  int walk_seed = 0;      // > 0: a CF-compliant random walk first
};

// A family's approach within CF_i, computed once and shared by its sign
// combinations (the approach does not depend on the signs; recomputing it
// for each was a tenth of the paper example's search), with the departure
// prepared on it at each subdivision tried.
struct ApproachCache {
  bool done = false;
  NumericPath path;  // ok: the points from q_start; else reason
  std::map<std::size_t, SharedDeparture> by_subdivision;
};

}  // namespace

std::vector<Attempt> departure_attempts(const SearchContext& ctx) {
  SeekStage pivots;
  for (const auto& c : ctx.assignment.changes) {
    if (std::optional<SeekStage> s = departure_approach(ctx.scene, c)) {
      pivots.phi.insert(pivots.phi.end(), s->phi.begin(), s->phi.end());
      pivots.target.insert(pivots.target.end(), s->target.begin(), s->target.end());
    }
  }
  // Rows that may move either way: every combination of signs (up to 8).
  const int free_rows = free_sign_rows(ctx);
  const int combos = 1 << std::min(free_rows, 3);
  auto signs_of = [free_rows](int combo) {
    std::vector<int> signs;
    for (int b = 0; b < std::max(free_rows, 1); ++b) signs.push_back((combo >> (b % 3)) & 1 ? -1 : 1);
    return signs;
  };
  auto named = [combos](const std::string& name, int combo) {
    return combos > 1 ? name + " signs " + std::to_string(combo) : name;
  };
  // The approach a family's variants share: to the pivots (held as asked),
  // a random walk, or none (an empty path).
  auto approach = [&ctx, pivots](const DepartureApproach& how) {
    NumericPath np;
    if (!how.to_pivot) {
      np.ok = true;
      np.points.push_back(ctx.q_start);
      if (how.walk_seed > 0)
        np.points.push_back(approach_walk(ctx, how.walk_seed));
      return np;
    }
    if (pivots.phi.empty()) {
      np.reason = "no pivot to approach";
      return np;
    }
    SeekStyle style;
    style.long_way = how.long_way;
    if (how.held == DepartureApproach::Held::LinkDirections) style.held = link_directions(ctx.q_start);
    if (how.held == DepartureApproach::Held::JointTurns) style.held = joint_turns(ctx.scene.chain.links());
    np = seek_targets(ctx.scene, *ctx.from.system, pivots.phi, pivots.target, ctx.q_start, ctx.size, style);
    if (!np.ok) np.reason = "approach: " + np.reason;
    return np;
  };
  std::vector<Attempt> attempts;
  auto variant = [&](const std::string& family, DepartureApproach how) {
    auto cache = std::make_shared<ApproachCache>();
    for (int combo = 0; combo < combos; ++combo) {
      const std::string name = named(family, combo);
      attempts.push_back({name,
                          [&ctx, signs = signs_of(combo), how, name, cache, approach](std::string& why, std::size_t& level) -> std::optional<PathCandidate> {
                            if (!cache->done) {
                              cache->path = approach(how);
                              cache->done = true;
                            }
                            const NumericPath& np = cache->path;
                            if (!np.ok) {
                              why = np.reason;
                              return std::nullopt;
                            }
                            if (!how.to_pivot) {
                              const std::vector<std::vector<double>> waypoints(np.points.begin() + 1, np.points.end());
                              return leave_after(ctx, cache->by_subdivision[0], waypoints, signs, name, why);
                            }
                            // Follow the numeric approach closely enough: more waypoints
                            // when sparse ones cut a corner through A.
                            const std::vector<std::size_t> counts{4, 16, 64};
                            for (std::size_t l = level; l < counts.size(); ++l) {
                              if (l > 0 && np.points.size() <= counts[l - 1] + 1) {
                                if (l == level) why = "no finer subdivision of the numeric path";
                                return std::nullopt;
                              }
                              std::vector<std::vector<double>> waypoints;
                              for (std::size_t k : subsample(np.points.size(), counts[l]))
                                if (k > 0) waypoints.push_back(np.points[k]);
                              SharedDeparture& shared = cache->by_subdivision[counts[l]];
                              if (std::optional<PathCandidate> c = leave_after(ctx, shared, waypoints, signs, name, why)) {
                                level = l;
                                return c;
                              }
                              // (A finer approach chooses other slices along it, and so
                              // leaves in another direction: worth trying when this one
                              // could be prepared at all.)
                              if (!shared.prepared) return std::nullopt;
                            }
                            return std::nullopt;
                          },
                          std::size_t(how.to_pivot ? 3 : 1)});
    }
  };
  for (std::size_t hk = 0; hk < ctx.options.hints.size(); ++hk) {
    auto shared = std::make_shared<SharedDeparture>();  // (one route to the hint for every sign)
    for (int combo = 0; combo < combos; ++combo) {
      const std::string name = named("reverse-end" + (hk ? "-" + std::to_string(hk + 1) : std::string()), combo);
      attempts.push_back({name, [&ctx, signs = signs_of(combo), hk, name, shared](std::string& why, std::size_t&) -> std::optional<PathCandidate> {
                            std::optional<std::vector<std::vector<double>>> route;
                            if (!shared->done) {
                              route = compliant_route(ctx, ctx.options.hints[hk]);
                              if (!route) {
                                shared->done = true;
                                shared->reason = "no CF-compliant route to the reverse end";
                              }
                            }
                            return leave_after(ctx, *shared, route ? *route : std::vector<std::vector<double>>{}, signs, name, why);
                          }});
    }
  }
  if (!ctx.options.hints.empty()) return attempts;
  using Held = DepartureApproach::Held;
  variant("direct", {});
  if (!ctx.options.try_variants) return attempts;
  variant("approach-pivot", {true, false, Held::Nothing, 0});
  // The pivot approached as a translation (every link's direction held)
  // or moving the chain rigidly: the minimum-norm approach turns the
  // joints as it slides, and links meet each other or A on the way
  // (DESIGN §5's "a translation of e^B along e^A is needed first").
  variant("translate-to-pivot", {true, false, Held::LinkDirections, 0});
  if (ctx.scene.chain.links() > 1) variant("rigid-to-pivot", {true, false, Held::JointTurns, 0});
  if (ctx.options.random_approaches) {
    variant("approach-walk", {false, false, Held::Nothing, 2});
    variant("approach-walk-2", {false, false, Held::Nothing, 3});
    variant("approach-walk-3", {false, false, Held::Nothing, 4});
  }
  variant("approach-pivot-long-way", {true, true, Held::Nothing, 0});
  return attempts;
}

}  // namespace csgen::transition_detail

namespace csgen {

// The walks approach_walk() would compute, for every walk seed the variants use.
std::vector<std::vector<double>> approach_walks(const Scene& scene, const StateAnchor& from,
                                                const TransitionOptions& options) {
  const std::vector<double> q0 = transition_detail::start_configuration(from);
  std::vector<std::vector<double>> out;
  for (int k = 1; k <= transition_detail::kApproachWalks; ++k)
    out.push_back(transition_detail::walk_from_start(scene, *from.system, q0, options.seed, k));
  return out;
}

}  // namespace csgen
