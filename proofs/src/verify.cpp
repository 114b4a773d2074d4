#include "csgen/proofs/verify.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <optional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "classify.h"
#include "csgen/kernel/byte_codec.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/scene_io.h"
#include "graph_file.h"
#include "validation_file.h"
#include "krawczyk.h"
#include "model.h"
#include "views.h"

namespace csgen::proofs {
namespace {

// A failed check: the reason, as one line.
struct Failed {
  std::string reason;
};
[[noreturn]] void fail(const std::string& why) { throw Failed{why}; }

// ------------------------------------------------------- equations and facts

// Exact rational intervals, for the few strict inequalities read off a box.
struct RationalInterval {
  Rational lo, hi;
  RationalInterval operator-(const RationalInterval& o) const { return {lo - o.hi, hi - o.lo}; }
  RationalInterval operator*(const RationalInterval& o) const {
    const Rational a = lo * o.lo, b = lo * o.hi, c = hi * o.lo, d = hi * o.hi;
    return {std::min({a, b, c, d}), std::max({a, b, c, d})};
  }
  bool excludes_zero() const { return lo > 0 || hi < 0; }
};

// The strict facts of every configuration in `box` that the closure can use
// (Incidences::add_apart, add_off_line): points (A's vertices, chain
// vertices) whose boxes are disjoint, and points strictly off a line (A's
// edge lines, link lines).
void add_strict_facts(const Scene& scene, Incidences& inc, const RBox& box) {
  const int m = int(scene.polygon.size()), n = int(scene.chain.links());
  struct Bounds {
    RationalInterval x, y;
  };
  std::vector<Bounds> b;  // by point index: A's vertices, then chain vertices
  for (int v = 0; v < m; ++v) {
    const ExactPoint& p = scene.polygon.vertex(std::size_t(v));
    b.push_back({{p.x, p.x}, {p.y, p.y}});
  }
  for (int j = 0; j <= n; ++j) {
    const std::size_t x = std::size_t(2 * j), y = x + 1;
    b.push_back({{box.lo[x], box.hi[x]}, {box.lo[y], box.hi[y]}});
  }
  auto disjoint = [](const RationalInterval& u, const RationalInterval& v) { return u.hi < v.lo || v.hi < u.lo; };
  for (int p = 0; p < int(b.size()); ++p)
    for (int q = std::max(p + 1, m); q < int(b.size()); ++q)  // (A's vertices are apart by their positions)
      if (disjoint(b[std::size_t(p)].x, b[std::size_t(q)].x) || disjoint(b[std::size_t(p)].y, b[std::size_t(q)].y))
        inc.add_apart(p, q);
  // Line l through points u, v (an edge: its vertices; a link: its ends).
  // (A's vertices off A's edge lines are the scene's own facts, which the
  // closure knows: Incidences::close_rules.)
  for (int l = 0; l < m + n; ++l) {
    const int u = l < m ? l : m + (l - m), v = l < m ? int(scene.polygon.next(std::size_t(l))) : m + (l - m) + 1;
    const Bounds &U = b[std::size_t(u)], &V = b[std::size_t(v)];
    for (int p = l < m ? m : 0; p < int(b.size()); ++p) {
      if (p == u || p == v) continue;
      const Bounds& P = b[std::size_t(p)];
      const RationalInterval cross = (V.x - U.x) * (P.y - U.y) - (V.y - U.y) * (P.x - U.x);
      if (cross.excludes_zero()) inc.add_off_line(p, l);
    }
  }
}

// The facts of a set of rows: each recognised row's meaning (unrecognised
// rows, e.g. slices and progress rows, state nothing the checker uses).
Incidences closure_of(const Scene& scene, const Catalogue& cat, const std::vector<Poly>& rows,
                      const RBox* holding = nullptr) {
  Incidences inc(scene, cat);
  for (const Poly& p : rows)
    for (const Fact& f : cat.recognise(p)) inc.add(f);
  if (holding) add_strict_facts(scene, inc, *holding);
  inc.close();
  return inc;
}

bool has_proportional(const std::vector<Poly>& rows, const Poly& f) {
  return std::any_of(rows.begin(), rows.end(), [&](const Poly& r) { return proportional(r, f); });
}

// Every equation of the CF (and every link length) holds wherever `rows`
// vanish: present among them, or implied by their facts.
void require_cf_equations(const Scene& scene, const Catalogue& cat, const std::set<Pc>& cf, const std::vector<Poly>& rows,
                          const Incidences& inc, const std::string& what) {
  for (const Fact& f : cat.lengths())
    if (!has_proportional(rows, f.poly) && !inc.fixes_length(f.p))
      fail(what + " lacks the length equation of link e" + std::to_string(f.p));
  for (const Pc& pc : cf) {
    for (const Fact& f : cat.of_pc(pc)) {
      if (!has_proportional(rows, f.poly) && !inc.implies(f)) fail(what + " does not force " + to_string(pc));
    }
  }
  (void)scene;
}

// Every row holds on the CF's manifold: a CF equation or length, or a fact
// the CF's equations imply. (So the rows define the CF's manifold, no more.)
void require_only_cf_equations(const Scene& scene, const Catalogue& cat, const std::set<Pc>& cf, const std::vector<Poly>& rows,
                               const std::string& what) {
  Incidences mine(scene, cat);
  for (const Pc& pc : cf)
    for (const Fact& f : cat.of_pc(pc)) mine.add(f);
  mine.close();
  for (const Poly& p : rows) {
    const std::vector<Fact> facts = cat.recognise(p);
    if (facts.empty()) fail(what + " has an equation that is not the CF's: " + p.to_string());
    bool ok = false;
    for (const Fact& f : facts) {
      if (f.kind == Fact::Kind::Length) ok = true;
      for (const Pc& pc : cf)
        for (const Fact& g : cat.of_pc(pc)) ok = ok || proportional(g.poly, p);
      ok = ok || mine.implies(f);
    }
    if (!ok) fail(what + " has an equation the CF does not imply: " + p.to_string());
  }
}

// Rank of the Jacobian of polynomials at an exact point (exact elimination).
int exact_rank(const std::vector<Poly>& f, const std::vector<Rational>& x) {
  const std::size_t n = x.size();
  std::vector<std::vector<Rational>> J(f.size(), std::vector<Rational>(n, Rational(0)));
  for (std::size_t r = 0; r < f.size(); ++r) {
    for (const Term& t : f[r].terms()) {
      if (t.i < 0) continue;
      if (t.j < 0) {
        J[r][std::size_t(t.i)] += t.c;
      } else {
        J[r][std::size_t(t.i)] += t.c * x[std::size_t(t.j)];
        J[r][std::size_t(t.j)] += t.c * x[std::size_t(t.i)];
      }
    }
  }
  int rank = 0;
  for (std::size_t col = 0; col < n && std::size_t(rank) < J.size(); ++col) {
    std::size_t piv = std::size_t(rank);
    while (piv < J.size() && J[piv][col] == 0) ++piv;
    if (piv == J.size()) continue;
    std::swap(J[piv], J[std::size_t(rank)]);
    for (std::size_t r = 0; r < J.size(); ++r) {
      if (r == std::size_t(rank) || J[r][col] == 0) continue;
      const Rational q = J[r][col] / J[std::size_t(rank)][col];
      for (std::size_t k = col; k < n; ++k) J[r][k] -= q * J[std::size_t(rank)][k];
    }
    ++rank;
  }
  return rank;
}

std::vector<Ival> hull_of(const RBox& b) {
  std::vector<Ival> out;
  for (std::size_t i = 0; i < b.size(); ++i) out.push_back(Arith<Ival>::hull(b.lo[i], b.hi[i]));
  return out;
}

void require_classified(const ClassificationResult& c, const std::set<Pc>& expected, const std::string& what) {
  if (!c.decided) fail(what + ": undecided (" + c.undecided_at + ")");
  if (!c.free) fail(what + ": not free (" + c.violation + ")");
  if (c.cf != expected) fail(what + " has CF " + to_string(c.cf) + ", not " + to_string(expected));
}

// ------------------------------------------------------------------ states

// What pictures and users read of a state beside its certificate: the float
// view near the certified box or point, the certificate's copies of CF and
// dimension, and the labels recomputed from the same box or point.
template <class NT>
void check_state_views(const Scene& scene, const Incidences& inc, const FileState& s, const std::vector<NT>& coords, const Rational& slack) {
  if (auto why = state_view_problem(s, slack)) fail(*why);
  if (!s.views.joint_states && !s.views.b_labels) return;
  if (auto why = label_problem(s.views, view_labels<NT>(scene, inc, coords))) fail(*why);
}

void check_state(const Scene& scene, const Catalogue& cat, const FileState& s, const Rational& slack) {
  const std::size_t vars = 2 * (scene.chain.links() + 1);
  std::vector<Poly> cf_equations;
  for (const Fact& f : cat.lengths()) cf_equations.push_back(f.poly);
  for (const Pc& pc : s.cf)
    for (const Fact& f : cat.of_pc(pc)) cf_equations.push_back(f.poly);
  if (s.exact) {
    for (const Poly& p : cf_equations)
      if (p.evaluate(s.vertices) != 0) fail("the exact configuration does not satisfy " + p.to_string() + " = 0");
    const int dimension = int(vars) - exact_rank(cf_equations, s.vertices);
    if (dimension != s.dimension) fail("dimension " + std::to_string(s.dimension) + " claimed, " + std::to_string(dimension) + " found");
    Incidences inc = closure_of(scene, cat, cf_equations);
    require_classified(classify_configuration<Rational>(scene, inc, s.vertices), s.cf, "the exact configuration");
    check_state_views(scene, inc, s, s.vertices, slack);
    return;
  }
  // The system is the CF's (rebuilt here), no more and no less; with the
  // slices it is square, and Krawczyk proves its unique zero in the box.
  Incidences inc = closure_of(scene, cat, s.system);
  require_cf_equations(scene, cat, s.cf, s.system, inc, "the state's system");
  require_only_cf_equations(scene, cat, s.cf, s.system, "the state's system");
  if (s.system.size() + s.slices.size() != vars) fail("the system with its slices is not square");
  if (int(s.slices.size()) != s.dimension) {
    fail("dimension " + std::to_string(s.dimension) + " claimed, the certificate fixes " + std::to_string(s.slices.size()));
  }
  std::vector<Poly> square = s.system;
  square.insert(square.end(), s.slices.begin(), s.slices.end());
  if (!point_krawczyk(square, s.box, s.centre)) fail("the Krawczyk test fails on the box");
  const std::vector<Ival> box = hull_of(s.box);
  require_classified(classify_configuration<Ival>(scene, inc, box), s.cf, "the box");
  check_state_views(scene, inc, s, box, slack);
}

// ------------------------------------------------------------- transitions

}  // namespace

bool neighbouring(const Pc& p, const Pc& q, const Scene& scene) {
  // Same element of one object, adjacent elements of the other (a vertex
  // and an edge it bounds are adjacent).
  auto adjacent_a = [&](char k1, int i1, char k2, int i2) {
    const int m = int(scene.polygon.size());
    if (k1 == k2) return false;
    const int v = k1 == 'v' ? i1 : i2, e = k1 == 'e' ? i1 : i2;
    return v == e || v == (e + 1) % m;
  };
  auto adjacent_b = [&](char k1, int i1, char k2, int i2) {
    if (k1 == k2) return false;
    const int v = k1 == 'v' ? i1 : i2, e = k1 == 'e' ? i1 : i2;
    return v == e || v == e + 1;
  };
  if (p.kind_a == q.kind_a && p.a == q.a) return adjacent_b(p.kind_b, p.b, q.kind_b, q.b);
  if (p.kind_b == q.kind_b && p.b == q.b) return adjacent_a(p.kind_a, p.a, q.kind_a, q.a);
  return false;
}

namespace {

int constraints(const Pc& p) { return (p.kind_a == 'v' && p.kind_b == 'v') || p.ee() ? 2 : 1; }

// The paper's categories from the two PC types (v-e, e-v, v-v, e-e).
int category(const Pc& from, const Pc& to) {
  auto type = [](const Pc& p) { return std::string(1, p.kind_a) + "-" + std::string(1, p.kind_b); };
  const std::string f = type(from), t = type(to);
  if (f == "v-e" && t == "e-e") return 1;
  if (f == "e-e" && t == "v-e") return 2;
  if (f == "e-v" && t == "e-e") return 3;
  if (f == "e-e" && t == "e-v") return 4;
  if (f == "v-v" && t == "e-v") return 5;
  if (f == "e-v" && t == "v-v") return 6;
  if (f == "v-e" && t == "v-v") return 7;
  if (f == "v-v" && t == "v-e") return 8;
  return 0;
}

// The edge's claims: LN neighbours, and a keep/change/remove assignment that
// turns CF_i into CF_j in the claimed direction.
void check_claims(const Scene& scene, const FileTransition& t, const std::set<Pc>& cf_i, const std::set<Pc>& cf_j) {
  if (cf_i == cf_j) fail("from and to have the same CF");
  if (cf_j.size() > cf_i.size()) fail("CF_j has more PCs than CF_i: not an LN neighbour");
  for (const Pc& q : cf_j) {
    bool ok = cf_i.count(q) > 0;
    for (const Pc& p : cf_i) ok = ok || neighbouring(p, q, scene);
    if (!ok) fail(to_string(q) + " is neither in CF_i nor a neighbour of one of its PCs: not an LN neighbour");
  }
  std::set<Pc> result, seen;
  int keeps = 0, removes = 0, ups = 0, downs = 0;
  for (const FileChange& c : t.changes) {
    if (!cf_i.count(c.from) || !seen.insert(c.from).second) fail("the changes do not name each PC of CF_i once");
    if (c.action == "keep") {
      ++keeps;
      result.insert(c.from);
    } else if (c.action == "remove") {
      ++removes;
      ++downs;
    } else {
      if (!neighbouring(c.from, c.to, scene)) fail(to_string(c.from) + " -> " + to_string(c.to) + " is not a change to a neighbouring PC");
      if (category(c.from, c.to) != c.category) fail(to_string(c.from) + " -> " + to_string(c.to) + " is not of category " + std::to_string(c.category));
      (constraints(c.to) > constraints(c.from) ? ups : downs) += 1;
      result.insert(c.to);
    }
  }
  if (seen.size() != cf_i.size()) fail("the changes do not name each PC of CF_i once");
  if (keeps == int(cf_i.size())) fail("every PC is kept");
  if (removes == int(cf_i.size())) fail("every PC is removed");
  if (result != cf_j) fail("the changes give " + to_string(result) + ", not " + to_string(cf_j));
  if (ups > 0 && downs > 0) fail("the changes mix gaining and losing constraints: not a neighbouring transition");
  const std::string kind = ups > 0 ? "arrival" : "departure";
  if (t.kind != kind) fail("claimed kind " + t.kind + ", but the changes make it " + (kind == "arrival" ? "an arrival" : "a departure"));
}

std::vector<Poly> side(const FileSegment& s, bool at_one) {
  std::vector<Poly> out;
  for (const Row& r : s.rows) out.push_back(at_one ? r.p1 : r.p0);
  return out;
}

// Each row of `next` vanishes wherever the rows of `prev` do: proportional
// to one of them, a fact their facts imply, or zero once the coordinates
// they fix are substituted.
bool implied_by(const std::vector<Poly>& next, const std::vector<Poly>& prev, const Incidences& prev_inc, const Catalogue& cat) {
  const std::map<int, Rational> fixed = prev_inc.fixed_coordinates();
  for (const Poly& p : next) {
    if (has_proportional(prev, p)) continue;
    const std::vector<Fact> facts = cat.recognise(p);
    if (std::any_of(facts.begin(), facts.end(), [&](const Fact& f) { return prev_inc.implies(f); })) continue;
    if (p.substitute(fixed).is_zero()) continue;
    return false;
  }
  return true;
}

bool same_rows(const std::vector<Poly>& a, const std::vector<Poly>& b) {
  if (a.size() != b.size()) return false;
  for (const Poly& p : a)
    if (!has_proportional(b, p)) return false;
  for (const Poly& p : b)
    if (!has_proportional(a, p)) return false;
  return true;
}

// q'(s) next to a segment's changing end, for the parts of one piece: the
// whole piece's enclosure where it exists, and for a part its own (over the
// part's hull, narrower), within the piece's. The mean value form on a part
// that reaches the end needs q' there only: p(q(s)) = p'(xi) (s - end), xi
// between s and the end.
struct EndVelocity {
  const std::vector<Row>* rows = nullptr;
  const std::vector<CompiledRow>* compiled = nullptr;
  const Tube* tube = nullptr;
  std::optional<std::vector<Ival>> whole;
  MeanValueEnd<Ival> end;  // the end, its side and exact configuration; velocities per part

  std::optional<MeanValueEnd<Ival>> for_part(const Rational& a, const Rational& b) const {
    std::optional<std::vector<Ival>> v = whole;
    if (a != tube->s_lo || b != tube->s_hi) {
      if (std::optional<std::vector<Ival>> own = velocity_enclosure(*rows, *compiled, *tube, a, b)) {
        if (whole) {
          for (std::size_t i = 0; i < own->size(); ++i)
            if (!(*own)[i].intersect((*whole)[i])) return std::nullopt;  // (both hold q': not for a true path)
        }
        v = std::move(own);
      }
    }
    if (!v) return std::nullopt;
    MeanValueEnd<Ival> mv = end;
    for (std::size_t j = 0; 2 * j + 1 < v->size(); ++j) mv.chain_velocity.push_back({(*v)[2 * j], (*v)[2 * j + 1]});
    return mv;
  }
};

// The classification over the tube's part for s in [a, b] with every
// coordinate a first-order form in sigma = s - s_mid: c + sigma t +- r,
// sigma in [a - s_mid, b - s_mid] (kernel/first_order_form.h). A predicate
// that moves along the part keeps its variation tied to sigma, so this
// decides much of what the part's hull leaves undecided.
ClassificationResult classify_tube_forms(const Scene& scene, const Incidences& holds, const Tube& tube,
                                         const Rational& a, const Rational& b, const MeanValueEnd<Ival>* mv) {
  const Rational lo = a - tube.s_mid(), hi = b - tube.s_mid();
  // sigma^2 over [lo, hi], exactly: 0 inside when the range holds 0.
  const Rational lo2 = lo * lo, hi2 = hi * hi;
  const Rational sq_hi = std::max(lo2, hi2), sq_lo = (lo <= 0 && hi >= 0) ? Rational(0) : std::min(lo2, hi2);
  const FormParameter<Ival> sigma{Ival(lo, hi), Ival(sq_lo, sq_hi)};
  std::vector<FormIval> coords;
  for (std::size_t i = 0; i < tube.c.size(); ++i)
    coords.emplace_back(Ival(tube.c[i]), Ival(tube.t[i]), Ival(Rational(-tube.r[i]), tube.r[i]), sigma);
  std::optional<MeanValueEnd<FormIval>> form_mv;
  if (mv) {
    form_mv.emplace();
    form_mv->end = mv->end;
    form_mv->side = mv->side;
    form_mv->exact = mv->exact;
    for (const P2<Ival>& v : mv->chain_velocity)
      form_mv->chain_velocity.push_back({FormIval::constant(v.x), FormIval::constant(v.y)});
  }
  return classify_configuration<FormIval>(scene, holds, coords, form_mv ? &*form_mv : nullptr);
}

// The classification over the tube's part for s in [a, b]: over its hull,
// and where that is undecided (a long piece's hull is a coarse box of a
// link that turns, so a predicate near zero somewhere on it cannot be
// decided), over the part's tube as first-order forms, and where that is
// undecided too, over the two halves in s the same way, `splits` times at most.
// The parts cover the piece, so each being the CF held and free is the
// piece being so. The mean value form next to the changing end holds on
// any part that reaches that end, with that part's q'(s) enclosure (where
// a part has none, its halves are tried); the other parts are classified
// plainly.
ClassificationResult classify_tube(const Scene& scene, const Incidences& holds, const std::set<Pc>& expected,
                                   const Tube& tube, const Rational& a, const Rational& b, const EndVelocity* ev,
                                   int splits) {
  auto halves = [&] {
    const Rational m = (a + b) / 2;
    ClassificationResult left = classify_tube(scene, holds, expected, tube, a, m, ev, splits - 1);
    if (!(left.decided && left.free && left.cf == expected)) return left;
    return classify_tube(scene, holds, expected, tube, m, b, ev, splits - 1);
  };
  const bool reaches_end = ev && (ev->end.side > 0 ? b == 1 : a == 0);
  std::optional<MeanValueEnd<Ival>> mv;
  if (reaches_end) {
    mv = ev->for_part(a, b);
    if (!mv) {
      if (splits > 0) return halves();
      ClassificationResult c;
      c.decided = false;
      c.undecided_at = "no enclosure of q'(s) proven next to the changing end";
      return c;
    }
  }
  ClassificationResult c = classify_configuration<Ival>(scene, holds, hull_of(tube_hull(tube, a, b)), mv ? &*mv : nullptr);
  if (!c.decided) c = classify_tube_forms(scene, holds, tube, a, b, mv ? &*mv : nullptr);
  if (c.decided || splits == 0) return c;
  return halves();
}

// Where the path is known to be at the start of a segment.
struct Start {
  std::optional<std::vector<Rational>> point;  // an exact zero of G(., 0)
  RBox box;                                    // the zero lies in this box
  bool unique_zero_of_g0 = false;              // the box holds exactly one zero of G(., 0)
};

bool chains(const Start& k, const Tube& tube, const RBox& image) {
  const RBox tube0 = tube_at(tube, tube.s_lo);
  if (k.point) {
    for (std::size_t i = 0; i < k.point->size(); ++i)
      if ((*k.point)[i] < tube0.lo[i] || (*k.point)[i] > tube0.hi[i]) return false;
    return true;
  }
  if (inside(k.box, tube0)) return true;
  return k.unique_zero_of_g0 && inside(enclosure_at(tube, image, tube.s_lo), k.box);
}

struct TransitionCounts {
  std::size_t segments = 0, pieces = 0;
};

// Follows a witness path from `from`'s certified configuration: every
// piece's parametric Krawczyk test, the chaining of pieces and segments,
// each piece's classification (the mean value form next to a changing end).
// Returns where the path is at s = 1 of its last segment.
Start follow_path(const Scene& scene, const Catalogue& cat, const FileState& from, const std::vector<FileSegment>& segments,
                  TransitionCounts& counts) {
  const std::size_t vars = 2 * (scene.chain.links() + 1);
  Start start;
  if (from.exact) {
    for (const Row& r : segments[0].rows)
      if (r.p0.evaluate(from.vertices) != 0) fail("segment 0: the from-state's exact configuration is not a zero of G(., 0)");
    start.point = from.vertices;
  } else {
    std::vector<Poly> own = from.system;
    own.insert(own.end(), from.slices.begin(), from.slices.end());
    if (!same_rows(side(segments[0], false), own)) fail("segment 0: G(., 0) is not the from-state's system");
    start.box = from.box;
    start.unique_zero_of_g0 = true;
  }
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const FileSegment& seg = segments[k];
    const std::string where = "segment " + std::to_string(k);
    ++counts.segments;
    if (seg.rows.size() != vars) fail(where + ": G is not square");
    const std::vector<Poly> at0 = side(seg, false), at1 = side(seg, true);
    if (k > 0) {
      const FileSegment& prev = segments[k - 1];
      const std::vector<Poly> prev1 = side(prev, true);
      const Incidences prev_inc = closure_of(scene, cat, prev1);
      if (!implied_by(at0, prev1, prev_inc, cat)) fail(where + ": G(., 0) does not vanish where the previous segment ends");
      start.unique_zero_of_g0 = start.unique_zero_of_g0 && same_rows(at0, prev1);
    }
    // The CF held: its equations among the rows constant in s.
    std::vector<Poly> constant;
    for (const Row& r : seg.rows)
      if (r.p0 == r.p1) constant.push_back(r.p0);
    const Incidences holds = closure_of(scene, cat, constant);
    require_cf_equations(scene, cat, seg.holds, constant, holds, where + " (rows constant in s)");
    if (seg.pieces.empty()) fail(where + ": no pieces");
    std::optional<Incidences> end;
    if (seg.end_cf) {
      // At the changing end the configuration is in the end piece's tube
      // (its unique zero there, once that piece's Krawczyk test passes
      // below): points apart over that box are apart there.
      const std::vector<Poly>& end_rows = seg.end_side > 0 ? at1 : at0;
      const RBox at_end = seg.end_side > 0 ? tube_at(seg.pieces.back().tube, Rational(1))
                                           : tube_at(seg.pieces.front().tube, Rational(0));
      if (at_end.size() != vars) fail(where + ": a tube of the wrong size");
      end.emplace(closure_of(scene, cat, end_rows, &at_end));
      require_cf_equations(scene, cat, *seg.end_cf, end_rows, *end, where + " at its changing end");
    }
    const std::vector<CompiledRow> compiled = compile(seg.rows);
    Rational s_expected(0);
    RBox previous_enclosure;
    Tube previous_tube;
    for (std::size_t p = 0; p < seg.pieces.size(); ++p) {
      const FilePiece& piece = seg.pieces[p];
      const std::string pw = where + " piece " + std::to_string(p);
      ++counts.pieces;
      if (piece.tube.s_lo != s_expected || !(piece.tube.s_hi > piece.tube.s_lo) || piece.tube.s_hi > 1) {
        fail(pw + ": the pieces do not cover [0, 1] in order");
      }
      // (The checker works at 127 bits; a piece the generator proved at more
      // bits may fail here: a false alarm, never a false acceptance.)
      std::vector<Ival> K;
      switch (parametric_krawczyk(seg.rows, compiled, piece.tube, piece.image ? &*piece.image : nullptr, K)) {
        case ParametricOutcome::Passes: break;
        case ParametricOutcome::Fails: fail(pw + ": the parametric Krawczyk test fails");
        case ParametricOutcome::NotInStoredImage: fail(pw + ": the stored enclosure does not hold K");
      }
      // Where q(s) - x~(s) lies: the checker's own K (inside the stored
      // image, when the file gives one).
      const RBox image = outward_box(K);
      if (p == 0) {
        if (!chains(start, piece.tube, image)) fail(pw + ": does not chain with where the path is at s = 0");
      } else if (!inside(previous_enclosure, tube_at(piece.tube, piece.tube.s_lo)) &&
                 !inside(enclosure_at(piece.tube, image, piece.tube.s_lo), tube_at(previous_tube, piece.tube.s_lo))) {
        // Either the previous piece's zero at the shared s lies in this
        // tube, or this piece's lies in the previous tube's slice there,
        // which holds exactly one zero of G(., s) (its Krawczyk test passed):
        // either way the two are one zero.
        fail(pw + ": does not chain with the previous piece");
      }
      previous_enclosure = enclosure_at(piece.tube, image, piece.tube.s_hi);
      previous_tube = piece.tube;
      const bool at_change = seg.end_cf && ((seg.end_side > 0 && piece.tube.s_hi == 1) || (seg.end_side < 0 && piece.tube.s_lo == 0));
      std::optional<EndVelocity> ev;
      if (at_change) {
        ev.emplace();
        ev->rows = &seg.rows;
        ev->compiled = &compiled;
        ev->tube = &piece.tube;
        ev->whole = velocity_enclosure(seg.rows, compiled, piece.tube);  // (the checker's own)
        if (piece.velocity && (!ev->whole || !encloses(*piece.velocity, *ev->whole)))
          fail(pw + ": the stored derivative enclosure does not hold q'(s)");
        ev->end.end = &*end;
        ev->end.side = seg.end_side;
        // A departure that is the path's first segment from an exact state
        // starts exactly there (segment 0's G(., 0) vanishes at it, checked
        // above, and its tube at s = 0 holds it, checked below).
        if (k == 0 && from.exact && seg.end_side < 0) ev->end.exact = &from.vertices;
      }
      require_classified(classify_tube(scene, holds, seg.holds, piece.tube, piece.tube.s_lo, piece.tube.s_hi, ev ? &*ev : nullptr, 3),
                         seg.holds, pw);
      s_expected = piece.tube.s_hi;
    }
    if (s_expected != 1) fail(where + ": the pieces end before s = 1");
    // Where the segment ends: a point Krawczyk box of G(., 1) inside the last
    // tube, or the last enclosure.
    const Tube& last_tube = seg.pieces.back().tube;
    if (seg.end_tightened) {
      if (!inside(seg.end_box, tube_at(last_tube, Rational(1))) || !point_krawczyk(at1, seg.end_box, seg.end_centre)) {
        fail(where + ": the end box is not a Krawczyk box of G(., 1) inside the last tube");
      }
      start = Start{std::nullopt, seg.end_box, true};
    } else {
      start = Start{std::nullopt, previous_enclosure, false};
    }
  }
  return start;
}

// The endpoint: a certified configuration of `cf`, holding the path's end.
void check_endpoint(const Scene& scene, const Catalogue& cat, const FileWitness& w, const Start& end, const std::set<Pc>& cf) {
  const FileSegment& last = w.segments.back();
  const std::vector<Poly> end_rows = side(last, true);
  // (A file without an endpoint box: where the path is known to end.)
  const RBox& endpoint = w.endpoint ? *w.endpoint : end.box;
  if (w.endpoint_tightened) {
    if (!inside(endpoint, tube_at(last.pieces.back().tube, Rational(1))) || !point_krawczyk(end_rows, endpoint, w.endpoint_centre)) {
      fail("the endpoint box is not a Krawczyk box of G(., 1) inside the last tube");
    }
  } else if (!inside(end.box, endpoint)) {
    fail("the endpoint box does not hold the path's end");
  }
  // (With the endpoint box's strict facts: changes implied at the end by
  // others, DESIGN §5's dependent rows, follow from them.)
  const Incidences end_inc = closure_of(scene, cat, end_rows, &endpoint);
  require_cf_equations(scene, cat, cf, end_rows, end_inc, "G(., 1)");
  require_classified(classify_configuration<Ival>(scene, end_inc, hull_of(endpoint)), cf, "the endpoint");
}


// The region (index into the file's regions, or the representative itself
// when the file lists none) a representative belongs to; -1 if none.
int region_index(const FileState& s, int representative) {
  if (s.regions.empty()) return representative;
  for (std::size_t g = 0; g < s.regions.size(); ++g)
    for (int r : s.regions[g])
      if (r == representative) return int(g);
  return -1;
}

void check_transition(const Scene& scene, const Catalogue& cat, const GraphFile& file, const FileTransition& t,
                      TransitionCounts& counts, const Rational& slack) {
  if (!t.certified) fail("marked uncertified");
  const FileState& from_state = file.state(std::size_t(t.from));
  const FileState& to = file.state(std::size_t(t.to));
  check_claims(scene, t, from_state.cf, to.cf);
  if (auto why = transition_view_problem(t)) fail(*why);
  if (t.reverse_of >= 0) {
    // Certified as another transition run backwards: that one must be the
    // opposite motion (to -> from) with a witness of its own, and verifies
    // on its own (checked after all transitions, GraphCheck::finish).
    if (t.from_representative != -1) fail("a reversed transition starts at no representative (from_representative must be -1)");
    if (t.from_region >= 0) fail("a reversed transition leaves no known region (from_region must be absent)");
    return;
  }
  if (t.from_representative < 0 || t.from_representative > int(from_state.representatives.size())) {
    fail("from_representative " + std::to_string(t.from_representative) + " is not a representative of state " +
         std::to_string(t.from));
  }
  const FileState& from = from_state.representative(t.from_representative);
  const std::vector<FileSegment>& segments = t.witness.segments;
  if (segments.empty()) fail("no witness path");
  if (t.from_region >= 0 && t.from_region != region_index(from_state, t.from_representative)) {
    fail("from_region " + std::to_string(t.from_region) + " is not the region of representative " +
         std::to_string(t.from_representative));
  }
  if (t.to_region >= 0) fail("to_region is given, but only a reversed transition's end is a representative");
  // The segments' CFs: CF_i up to the last segment, whose changing end is
  // s = 1 (arrival: CF_i on [0, 1), CF_j at 1) or s = 0 (departure: CF_i
  // at 0, CF_j on (0, 1]).
  for (std::size_t k = 0; k + 1 < segments.size(); ++k) {
    if (segments[k].holds != from.cf || segments[k].end_cf) fail("segment " + std::to_string(k) + " does not stay in CF_i");
  }
  const FileSegment& last = segments.back();
  if (!last.end_cf) fail("the last segment changes no CF");
  if (t.kind == "arrival" && !(last.end_side > 0 && last.holds == from.cf && *last.end_cf == to.cf)) {
    fail("the last segment is not an arrival from CF_i at CF_j");
  }
  if (t.kind == "departure" && !(last.end_side < 0 && last.holds == to.cf && *last.end_cf == from.cf)) {
    fail("the last segment is not a departure from CF_i into CF_j");
  }
  const Start end = follow_path(scene, cat, from, segments, counts);
  check_endpoint(scene, cat, t.witness, end, to.cf);
  if (auto why = samples_problem(segments, t.samples, slack)) fail(*why);
}

// A join: a path within the state's CF from representative `from` to
// representative `to`, whose end is `to`'s own configuration: G(., 1) is
// its system and its box lies in the last tube at s = 1 (one zero of G(., 1)
// there) or holds the path's end (one zero of that system there); for an
// exact representative, its point is a zero of G(., 1) in that tube.
void check_join(const Scene& scene, const Catalogue& cat, const FileState& s, const FileJoin& j, TransitionCounts& counts,
                const Rational& slack) {
  if (auto why = samples_problem(j.witness.segments, j.samples, slack)) fail(*why);
  if (j.from == j.to) fail("joins a representative to itself");
  const FileState& from = s.representative(j.from);
  const FileState& to = s.representative(j.to);
  const std::vector<FileSegment>& segments = j.witness.segments;
  if (segments.empty()) fail("no witness path");
  for (std::size_t k = 0; k < segments.size(); ++k) {
    if (segments[k].holds != s.cf || segments[k].end_cf) fail("segment " + std::to_string(k) + " does not stay in the CF");
  }
  const Start end = follow_path(scene, cat, from, segments, counts);
  check_endpoint(scene, cat, j.witness, end, s.cf);
  const FileSegment& last = segments.back();
  const std::vector<Poly> at1 = side(last, true);
  const RBox tube1 = tube_at(last.pieces.back().tube, Rational(1));
  if (to.exact) {
    for (const Poly& p : at1)
      if (p.evaluate(to.vertices) != 0) fail("representative " + std::to_string(j.to) + "'s configuration is not a zero of G(., 1)");
    for (std::size_t i = 0; i < to.vertices.size(); ++i)
      if (to.vertices[i] < tube1.lo[i] || to.vertices[i] > tube1.hi[i]) fail("representative " + std::to_string(j.to) + " is not in the last tube");
    return;
  }
  std::vector<Poly> own = to.system;
  own.insert(own.end(), to.slices.begin(), to.slices.end());
  if (!same_rows(at1, own)) fail("G(., 1) is not representative " + std::to_string(j.to) + "'s system");
  if (!inside(to.box, tube1) && !inside(end.box, to.box)) {
    fail("the path's end is not shown to be representative " + std::to_string(j.to) + "'s configuration");
  }
}

// The regions the joins make (union-find; groups ascending, ordered by
// their first member), which the file's list must equal.
std::vector<std::vector<int>> regions_from_joins(const FileState& s) {
  const int k = int(s.representatives.size()) + 1;
  std::vector<int> parent(static_cast<std::size_t>(k));
  for (int r = 0; r < k; ++r) parent[std::size_t(r)] = r;
  auto root = [&](int r) {
    while (parent[std::size_t(r)] != r) r = parent[std::size_t(r)];
    return r;
  };
  for (const FileJoin& j : s.joins) {
    const int a = root(j.from), b = root(j.to);
    parent[std::size_t(std::max(a, b))] = std::min(a, b);
  }
  std::vector<std::vector<int>> out;
  std::map<int, std::size_t> index;
  for (int r = 0; r < k; ++r) {
    auto [it, fresh] = index.emplace(root(r), out.size());
    if (fresh) out.emplace_back();
    out[it->second].push_back(r);
  }
  return out;
}


// The check of one graph file, fed its transitions in any order and from
// several threads (transition() is thread-safe), so that a file can be
// checked while it is read (verify_graph_file) as well as from its DOM
// (verify_graph). States are checked first, serially; the seed flags need
// the statistics, written after the transitions, and are checked in
// finish(), which reports the failures in file order.
class GraphCheck {
 public:
  GraphCheck(const GraphFile& file, const VerifyOptions& options, const ItemNames* names)
      : file_(file), options_(options), names_(names), cat_(file.scene()), slack_(float_view_slack(file.scene())) {}

  void check_states() {
    const Scene& scene = file_.scene();
    std::map<std::set<Pc>, int> by_cf;
    for (std::size_t i = 0; i < file_.state_count(); ++i) {
      const FileState& s = file_.state(i);
      ++states_checked_;
      try {
        if (s.id != int(i)) fail("its id is not its position " + std::to_string(i));
        auto [it, fresh] = by_cf.emplace(s.cf, s.id);
        if (!fresh) fail("duplicates state " + std::to_string(it->second) + " (states are identified by their CF)");
        check_state(scene, cat_, s, slack_);
        for (std::size_t k = 0; k < s.representatives.size(); ++k) {
          try {
            check_state(scene, cat_, s.representatives[k], slack_);
          } catch (const Failed& f) {
            fail("representative " + std::to_string(k + 1) + ": " + f.reason);
          }
        }
        // Regions: every join a certified path between two representatives,
        // and the listed regions exactly what the joins make.
        for (std::size_t k = 0; k < s.joins.size(); ++k) {
          try {
            TransitionCounts join_counts;
            check_join(scene, cat_, s, s.joins[k], join_counts, slack_);
          } catch (const Failed& f) {
            fail("join " + std::to_string(k) + " (" + std::to_string(s.joins[k].from) + " -> " + std::to_string(s.joins[k].to) + "): " + f.reason);
          }
        }
        if (!s.joins.empty() && s.regions.empty()) fail("joins but no regions listed");
        if (!s.regions.empty() && s.regions != regions_from_joins(s)) fail("the regions listed are not those its certified joins make");
      } catch (const Failed& f) {
        state_failures_.emplace(i, f.reason);
        if (!options_.all) break;
      }
    }
    if (!options_.all && !state_failures_.empty()) stop_ = true;
  }

  // Whether further transitions are wanted (none after the first failure,
  // unless every failure is asked for).
  bool wants_transitions() const { return !stop_; }

  // Transition i, converted by `read` (which may throw InputError: the file
  // is bad, exit 2).
  template <class Read>
  void transition(std::size_t i, Read&& read) {
    if (stop_) return;
    try {
      check_one(i, read);
    } catch (...) {
      // An exhausted resource while recording (exit 3 from finish()), not
      // left to terminate a worker thread.
      std::lock_guard<std::mutex> lock(mutex_);
      if (!other_error_) other_error_ = std::current_exception();
      stop_ = true;
    }
  }

  // The first bad-input error a transition met, rethrown on the parsing
  // thread so that the rest of the file is not read for nothing.
  void rethrow_input_error() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (input_error_) throw *input_error_;
  }

 private:
  template <class Read>
  void check_one(std::size_t i, Read& read) {
    Summary me;
    TransitionCounts counts;
    std::optional<VerifyFailure> result;
    me.item = names_ ? names_->transitions.at(i) : "transition " + std::to_string(i);
    try {
      FileTransition t = read();
      if (!names_) me.item = "transition " + std::to_string(t.id) + " (" + std::to_string(t.from) + " -> " + std::to_string(t.to) + ")";
      me.read = true;
      me.from = t.from;
      me.to = t.to;
      me.reverse_of = t.reverse_of;
      me.from_representative = t.from_representative;
      me.to_region = t.to_region;
      me.kind = t.kind;
      me.samples = t.samples;
      if (t.id != int(i)) fail("its id is not its position " + std::to_string(i));
      check_transition(file_.scene(), cat_, file_, t, counts, slack_);
    } catch (const Failed& f) {
      result = VerifyFailure{me.item, f.reason};
      if (!options_.all) stop_ = true;
    } catch (const InputError& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!input_error_) input_error_ = e;
      stop_ = true;
    } catch (...) {
      // An internal error or an exhausted resource: rethrown by finish()
      // (exit 3), not left to terminate a worker thread (and the process).
      std::lock_guard<std::mutex> lock(mutex_);
      if (!other_error_) other_error_ = std::current_exception();
      stop_ = true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (summaries_.size() <= i) {
      summaries_.resize(i + 1);
      counts_.resize(i + 1);
      results_.resize(i + 1);
    }
    summaries_[i] = std::move(me);
    counts_[i] = counts;
    results_[i] = std::move(result);
  }

 public:

  // After the last transition: the checks across transitions (reverses,
  // duplicates), the seed flags, the statistics; failures in file order.
  VerifyReport finish(std::size_t count) {
    if (input_error_) throw *input_error_;
    if (other_error_) std::rethrow_exception(other_error_);
    VerifyReport out;
    if (const auto* d = options_.distribution) {
      const std::vector<std::string> others = d->gather(export_results());
      if (!d->owner) {
        out.ok = true;  // (not reported: the owner reports on every transition)
        return out;
      }
      for (const std::string& part : others) import_results(part);
      // Without --all one process stops at the first failure; the others
      // went on with their blocks: what lies beyond it is not reported.
      if (!options_.all) {
        for (std::size_t i = 0; i < results_.size(); ++i) {
          if (!results_[i]) continue;
          summaries_.resize(i + 1);
          counts_.resize(i + 1);
          results_.resize(i + 1);
          break;
        }
      }
    }
    // An empty graph certifies nothing: not a verified one. (A validation
    // report's certified items may be none: it has its own claims.)
    if (!names_ && file_.state_count() == 0) out.failures.push_back({"graph", "the file has no state: it certifies nothing"});
    for (std::size_t i = 0; i < states_checked_; ++i)  // (without --all, up to the first failing state)
      if (!state_failures_.count(i))
        if (auto why = seed_problem(file_, file_.state(i))) state_failures_.emplace(i, *why);
    for (const auto& [i, reason] : state_failures_) {
      const FileState& s = file_.state(i);
      if (options_.all || out.failures.empty()) out.failures.push_back({names_ ? names_->states.at(i) : "state " + std::to_string(s.id) + " " + to_string(s.cf), reason});
    }
    out.states = states_checked_;
    out.states_failed = state_failures_.size();
    const bool states_ok = out.failures.empty();
    const std::size_t checked = std::min(count, summaries_.size());
    summaries_.resize(checked);
    counts_.resize(checked);
    results_.resize(checked);
    check_reverses(count);
    if (!names_) check_duplicates();
    if (options_.all || states_ok) {
      for (std::size_t i = 0; i < checked; ++i) {
        ++out.transitions;
        out.segments += counts_[i].segments;
        out.pieces += counts_[i].pieces;
        if (results_[i]) {
          ++out.transitions_failed;
          if (options_.all || out.failures.empty()) out.failures.push_back(*results_[i]);
        }
      }
    }
    // The statistics that can be recounted (a validation report's synthetic
    // graph has none).
    if (options_.all || out.failures.empty()) {
      if (auto why = stats_problem(file_)) out.failures.push_back({"stats", *why});
    }
    out.ok = out.failures.empty();
    return out;
  }

 private:
  // The transitions this process checked, as bytes (Distribution::gather):
  // what finish() needs of each, its summary, counts and verdict. Exact
  // numbers travel as GMP's base-16 text.
  std::string export_results() {
    std::lock_guard<std::mutex> lock(mutex_);
    ByteWriter out;
    for (std::size_t i = 0; i < summaries_.size(); ++i) {
      const Summary& s = summaries_[i];
      if (s.item.empty()) continue;  // (not checked here)
      out.u64(i);
      out.u64(s.read);
      for (int v : {s.from, s.to, s.reverse_of, s.from_representative, s.to_region}) out.i64(v);
      out.str(s.kind);
      out.str(s.item);
      out.u64(s.samples.size());
      for (const auto& q : s.samples) {
        out.u64(q.size());
        for (const Rational& x : q) out.str(x.get_str(16));
      }
      out.u64(counts_[i].segments);
      out.u64(counts_[i].pieces);
      out.u64(results_[i].has_value());
      if (results_[i]) {
        out.str(results_[i]->item);
        out.str(results_[i]->reason);
      }
    }
    return out.take();
  }
  void import_results(const std::string& in) {
    ByteReader r(in, "verify --mpi result message");
    std::lock_guard<std::mutex> lock(mutex_);
    while (!r.done()) {
      const std::size_t i = std::size_t(r.u64());
      if (i >= Limits{}.max_transitions) throw std::runtime_error("verify --mpi: a transition index out of range");
      if (summaries_.size() <= i) {
        summaries_.resize(i + 1);
        counts_.resize(i + 1);
        results_.resize(i + 1);
      }
      Summary& s = summaries_[i];
      s.read = r.u64() != 0;
      for (int* f : {&s.from, &s.to, &s.reverse_of, &s.from_representative, &s.to_region}) *f = int(r.i64());
      s.kind = r.str();
      s.item = r.str();
      s.samples.assign(std::size_t(r.u64()), {});
      for (auto& q : s.samples) {
        q.resize(std::size_t(r.u64()));
        for (Rational& x : q) x = Rational(r.str(), 16);
      }
      counts_[i].segments = std::size_t(r.u64());
      counts_[i].pieces = std::size_t(r.u64());
      if (r.u64()) {
        VerifyFailure f;
        f.item = r.str();
        f.reason = r.str();
        results_[i] = std::move(f);
      } else {
        results_[i].reset();
      }
    }
  }

  // What a reversed transition needs of the one it names (checked at the end).
  struct Summary {
    bool read = false;
    int from = 0, to = 0, reverse_of = -1, from_representative = 0, to_region = -1;
    std::string kind;
    std::string item;
    std::vector<std::vector<Rational>> samples;  // drawn (a reversed one's are its reverse's, backwards)
  };

  // A reversed transition holds when the one it names is the opposite
  // motion (to -> from, the other kind), has a witness of its own, and
  // verified: its witness read from s = 1 to 0 is this motion.
  void check_reverses(std::size_t count) {
    for (std::size_t i = 0; i < summaries_.size(); ++i) {
      const Summary& me = summaries_[i];
      if (!me.read || me.reverse_of < 0 || results_[i]) continue;
      const std::size_t r = std::size_t(me.reverse_of);
      std::string why;
      if (r >= count) {
        why = "reverse_of names no transition";
      } else if (r >= summaries_.size() || !summaries_[r].read) {
        why = "transition " + std::to_string(me.reverse_of) + ", its reverse, was not checked";
      } else {
        const Summary& other = summaries_[r];
        if (other.reverse_of >= 0) why = "transition " + std::to_string(me.reverse_of) + " is itself a reverse";
        else if (other.from != me.to || other.to != me.from) why = "transition " + std::to_string(me.reverse_of) + " is not the opposite motion";
        else if (other.kind == me.kind) why = "transition " + std::to_string(me.reverse_of) + " has the same kind, " + me.kind + ", not the opposite";
        else if (results_[r]) why = "its reverse, transition " + std::to_string(me.reverse_of) + ", fails";
        else if (me.to_region >= 0 && me.to_region != region_index(file_.state(std::size_t(me.to)), other.from_representative))
          why = "to_region " + std::to_string(me.to_region) + " is not the region its reverse leaves";
        else if (!me.samples.empty() && !std::equal(me.samples.begin(), me.samples.end(), other.samples.rbegin(), other.samples.rend()))
          why = "its samples (drawn) are not those of its reverse, transition " + std::to_string(me.reverse_of) + ", backwards";
      }
      if (!why.empty()) results_[i] = VerifyFailure{me.item, why};
    }
  }

  // A transition is identified by its two states: a second one is a
  // duplicate (in a validation report, edges of duplicated foreign states
  // may share their CFs: not checked there).
  void check_duplicates() {
    std::map<std::pair<int, int>, std::size_t> seen;
    for (std::size_t i = 0; i < summaries_.size(); ++i) {
      const Summary& me = summaries_[i];
      if (!me.read || results_[i]) continue;
      auto [it, fresh] = seen.emplace(std::pair{me.from, me.to}, i);
      if (!fresh) {
        results_[i] = VerifyFailure{me.item, "duplicates transition " + std::to_string(it->second) + " (a transition is identified by its two states)"};
      }
    }
  }

  const GraphFile& file_;
  const VerifyOptions& options_;
  const ItemNames* names_;
  const Catalogue cat_;
  const Rational slack_;
  std::map<std::size_t, std::string> state_failures_;
  std::size_t states_checked_ = 0;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;  // guards what follows
  std::vector<Summary> summaries_;
  std::vector<TransitionCounts> counts_;
  std::vector<std::optional<VerifyFailure>> results_;
  std::optional<InputError> input_error_;
  std::exception_ptr other_error_;
};

// Transitions handed from the thread that parses the file to `threads`
// workers through a queue of bounded length: a streamed check holds the
// states and the transitions in flight, never the whole file's witnesses.
// With one thread the parsing thread checks each transition itself.
class TransitionQueue {
 public:
  using Work = std::function<void(std::size_t, nlohmann::json&&)>;
  TransitionQueue(int threads, Work work) : work_(std::move(work)), capacity_(std::size_t(4 * std::max(1, threads))) {
    try {
      for (int k = 0; k < threads && threads > 1; ++k)
        workers_.emplace_back([this] {
          run();
          release_thread_caches();  // (MPFR's per-thread caches: kernel/mpfi_interval.h)
        });
    } catch (...) {
      finish(false);  // (a thread that cannot start: the ones that did are joined)
      throw;
    }
  }
  // Unwinding (bad input, or an error on the parsing thread): the
  // transitions still queued are dropped, not checked first.
  ~TransitionQueue() { finish(std::uncaught_exceptions() == 0); }

  void push(std::size_t i, nlohmann::json&& element) {
    if (workers_.empty()) return work_(i, std::move(element));
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [&] { return queue_.size() < capacity_; });
    queue_.emplace_back(i, std::move(element));
    ready_.notify_one();
  }

  void finish(bool drain = true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
      if (!drain) queue_.clear();
    }
    space_.notify_all();
    ready_.notify_all();
    for (auto& w : workers_) w.join();
    workers_.clear();
  }

 private:
  void run() {
    for (;;) {
      std::pair<std::size_t, nlohmann::json> item;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] { return closed_ || !queue_.empty(); });
        if (queue_.empty()) return;
        item = std::move(queue_.front());
        queue_.pop_front();
      }
      space_.notify_one();
      work_(item.first, std::move(item.second));
    }
  }

  Work work_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<std::pair<std::size_t, nlohmann::json>> queue_;
  bool closed_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace

VerifyReport verify_graph(GraphFile& file, const VerifyOptions& options, const ItemNames* names) {
  const auto t0 = std::chrono::steady_clock::now();
  GraphCheck check(file, options, names);
  check.check_states();
  const std::size_t count = file.transition_count();
  // (Claims asked here, in order, on this thread: see Distribution.)
  std::vector<char> mine(count, 1);
  if (options.distribution)
    for (std::size_t i = 0; i < count; ++i) mine[i] = options.distribution->claim(i);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < count && check.wants_transitions(); i = next++)
      if (mine[i]) check.transition(i, [&] { return file.take_transition(i); });
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, options.threads); ++k)
    pool.emplace_back([&] {
      work();
      release_thread_caches();  // (MPFR's per-thread caches: kernel/mpfi_interval.h)
    });
  work();
  for (auto& th : pool) th.join();
  VerifyReport out = check.finish(count);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

namespace {

// The first difference between the file's embedded scene and the user's
// (exact values; names, descriptions and units are not compared).
std::string first_scene_difference(const Scene& file, const Scene& user) {
  auto point = [](const Point2<Rational>& p) { return "(" + to_exact_string(p.x) + ", " + to_exact_string(p.y) + ")"; };
  const Polygon &a = file.polygon, &b = user.polygon;
  if (a.size() != b.size()) return "polygon: " + std::to_string(a.size()) + " vertices in the file, " + std::to_string(b.size()) + " in the scene";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.vertex(i) != b.vertex(i)) return "polygon vertex " + std::to_string(i) + ": " + point(a.vertex(i)) + " in the file, " + point(b.vertex(i)) + " in the scene";
  }
  const Chain &c = file.chain, &d = user.chain;
  if (c.links() != d.links()) return "chain: " + std::to_string(c.links()) + " links in the file, " + std::to_string(d.links()) + " in the scene";
  for (std::size_t k = 0; k < c.links(); ++k) {
    if (c.length(k) != d.length(k)) return "link " + std::to_string(k) + ": length " + to_exact_string(c.length(k)) + " in the file, " + to_exact_string(d.length(k)) + " in the scene";
  }
  if (c.joint_limits().size() != d.joint_limits().size()) return "joint limits: given in one, not in the other";
  for (std::size_t j = 1; j <= c.joint_limits().size(); ++j) {
    const JointLimit &x = c.joint_limit(j), &y = d.joint_limit(j);
    if (x.lo_deg != y.lo_deg || x.hi_deg != y.hi_deg) return "joint v" + std::to_string(j) + ": limits differ";
  }
  if (file.seeds.size() != user.seeds.size()) return "seeds: " + std::to_string(file.seeds.size()) + " in the file, " + std::to_string(user.seeds.size()) + " in the scene";
  for (std::size_t k = 0; k < file.seeds.size(); ++k) {
    std::vector<std::string> p = file.seeds[k].pcs, q = user.seeds[k].pcs;
    std::sort(p.begin(), p.end());
    std::sort(q.begin(), q.end());
    if (p != q) return "seeds[" + std::to_string(k) + "]: another CF";
    if (file.seeds[k].guess != user.seeds[k].guess) return "seeds[" + std::to_string(k) + "]: another guess";
  }
  return "";
}

}  // namespace

namespace {

// The user's scene (--scene): "paper" or a scene file.
Scene user_scene(const VerifyOptions& options) {
  return options.scene == "paper" ? builtin_paper_scene() : read_scene_file(options.scene);
}

// A whole document already in memory: a validation report, or a graph file
// whose members came in an order that cannot be streamed.
VerifyReport verify_document(nlohmann::json root, const std::string& path, const VerifyOptions& options) {
  const nlohmann::json* format = root.is_object() && root.contains("format") ? &root["format"] : nullptr;
  if (!options.scene.empty()) {
    // The user's scene, and the file's (read again below with the rest).
    auto it = root.is_object() ? root.find("scene") : root.end();
    if (it == root.end()) throw InputError(path, "", "missing \"scene\"");
    const std::string difference = first_scene_difference(scene_from_json(*it, path, "scene"), user_scene(options));
    if (!difference.empty()) {
      VerifyReport out;
      out.failures.push_back({"scene", "the file's scene is not " + options.scene + ": " + difference});
      return out;
    }
  }
  if (format && format->is_string() && format->get<std::string>() == "csgen-validation/1") {
    VerifyOptions whole = options;
    whole.distribution = nullptr;  // (a report is checked whole by every process: its claims span its items)
    return verify_validation_report(std::move(root), path, whole);
  }
  GraphFile file(std::move(root), path);  // (not const: transitions are taken out one by one)
  return verify_graph(file, options, nullptr);
}

// A graph file checked as it is parsed: when the transitions' array opens
// after the format, the scene and the states (as csgen writes them), the
// states are checked and each transition is handed to the workers as soon
// as its text has been read, then dropped. Otherwise the transitions are
// kept and the document is checked whole (verify_document).
class StreamedVerification {
 public:
  StreamedVerification(const std::string& path, const VerifyOptions& options) : path_(path), options_(options) {}

  JsonArrayStream stream() {
    return {"transitions", [this](nlohmann::json& before) { opened(before); },
            [this](nlohmann::json&& element, std::size_t i) { return element_read(std::move(element), i); }};
  }

  VerifyReport finish(nlohmann::json root) {
    if (queue_) queue_->finish();
    if (scene_failure_) return std::move(*scene_failure_);
    if (!check_) {
      if (buffered_) root["transitions"] = std::move(*buffered_);
      return verify_document(std::move(root), path_, options_);
    }
    file_->finish_stream(root, streamed_);
    return check_->finish(streamed_);
  }

 private:
  void opened(nlohmann::json& before) {
    const auto format = before.find("format");
    if (!GraphFile::header_complete(before) || !format->is_string() || format->get<std::string>() != "csgen-graph/1") {
      buffered_ = nlohmann::json::array();
      return;
    }
    if (!options_.scene.empty()) {
      // (Before the states are read, as when the file is checked whole.)
      const std::string difference = first_scene_difference(scene_from_json(before["scene"], path_, "scene"), user_scene(options_));
      if (!difference.empty()) {
        scene_failure_.emplace();
        scene_failure_->failures.push_back({"scene", "the file's scene is not " + options_.scene + ": " + difference});
        return;  // (the transitions are still read, the file must parse, and dropped)
      }
    }
    file_.emplace(before, path_, Limits{}, GraphFile::Streamed{});
    before["states"] = nullptr;  // (converted: its DOM is not needed while the transitions stream)
    check_.emplace(*file_, options_, nullptr);
    check_->check_states();
    queue_.emplace(options_.threads, [this](std::size_t i, nlohmann::json&& tj) {
      check_->transition(i, [&] { return file_->convert_transition(tj, i); });
    });
  }

  // Returns whether the element was dropped (its text is no longer held).
  bool element_read(nlohmann::json&& element, std::size_t i) {
    if (i >= Limits{}.max_transitions) {
      throw InputError(path_, "transitions", "more than " + std::to_string(Limits{}.max_transitions) + " transitions");
    }
    streamed_ = i + 1;
    if (buffered_) {
      buffered_->push_back(std::move(element));
      return false;
    }
    if (check_) check_->rethrow_input_error();
    const auto* d = options_.distribution;
    if (queue_ && check_->wants_transitions() && (!d || d->claim(i))) queue_->push(i, std::move(element));
    return true;
  }

  const std::string& path_;
  const VerifyOptions& options_;
  std::optional<GraphFile> file_;
  std::optional<GraphCheck> check_;
  std::optional<TransitionQueue> queue_;
  std::optional<nlohmann::json> buffered_;  // the transitions, when they cannot be checked as they come
  std::optional<VerifyReport> scene_failure_;
  std::size_t streamed_ = 0;
};

}  // namespace

VerifyReport verify_graph_file(const std::string& path, const VerifyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // The file is read as it is checked: memory holds the states and the
  // transitions in flight, not the file, so files larger than memory
  // verify. At most 512 MiB of its text is held at once (what is not
  // streamed, one transition, or all of them when they must be kept);
  // 64 GiB in all, which only bounds a hostile file's time.
  StreamedVerification verification(path, options);
  nlohmann::json rest = read_json_file_exact_streaming(path, verification.stream(), JsonLimits{}, std::size_t(64) << 30);
  VerifyReport out = verification.finish(std::move(rest));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace csgen::proofs
