#pragma once
// The checker's classification of a configuration, exact (NT = Rational)
// or over a box (NT = Ival): which pairs touch, which touching
// pairs are principal, and whether the configuration is free, following
// DESIGN.md §3-§4 literally. Predicates that the equations force to zero
// are taken from the incidences; every other sign must be certain, or the
// classification is undecided. Next to a changing end of a path piece, the
// predicates that the end's equations force to zero get their sign from the
// mean value form with an enclosure of q'(s).

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "arith.h"
#include "model.h"

namespace csgen::proofs {

template <class NT>
struct MeanValueEnd {
  const Incidences* end = nullptr;     // the incidences at the changing end
  std::vector<P2<NT>> chain_velocity;  // enclosure of d/ds of each chain vertex
  int side = 0;                        // +1: the end is s = 1 (piece before it); -1: s = 0 (after it)
  // The configuration at the end when it is known exactly (a departure
  // leaving an exact state at once: x0, y0, x1, ...): a predicate that
  // vanishes there exactly gets the mean value form too.
  const std::vector<Rational>* exact = nullptr;
};

// What a graph file's pictures label (DESIGN §4: each joint's turn, each
// chain vertex's convexity relative to A), in the generator's names:
// joints "--", "-", "0", "+", "++", "fold", or "?" where undecided; chain
// vertices "no contact", "convex", "concave", or "undecided".
struct ViewLabels {
  std::vector<std::string> joint_states;  // joints v1 .. v(n-1)
  std::vector<std::string> b_labels;      // chain vertices v0 .. vn
};

struct ClassificationResult {
  bool decided = true;
  std::string undecided_at;
  std::set<Pc> cf;
  bool free = true;
  std::string violation;
};

template <class NT>
class Classifier {
 public:
  Classifier(const Scene& scene, const Incidences& inc, const std::vector<NT>& coords, const MeanValueEnd<NT>* mv)
      : scene_(scene), A_(scene.polygon), inc_(inc), mv_(mv), m_(int(A_.size())), n_(int(scene.chain.links())) {
    for (int v = 0; v < m_; ++v) pts_.push_back({Arith<NT>::from(A_.vertex(std::size_t(v)).x), Arith<NT>::from(A_.vertex(std::size_t(v)).y)});
    // A chain vertex the equations put at an exact position (a v-v pin, or
    // on two fixed lines) is taken there, and does not move along a path:
    // tighter than its box.
    for (int j = 0; j <= n_; ++j) {
      fixed_.push_back(inc.position(B(j)).has_value());
      if (const std::optional<ExactPoint> at = inc.position(B(j))) {
        pts_.push_back({Arith<NT>::from(at->x), Arith<NT>::from(at->y)});
      } else {
        pts_.push_back({coords[std::size_t(2 * j)], coords[std::size_t(2 * j + 1)]});
      }
    }
  }

  ClassificationResult run() {
    touching_pairs();
    if (out_.decided) principal();
    if (out_.decided) freeness();
    return out_;
  }

  // The labels (ViewLabels) of this configuration, from its own signs.
  ViewLabels labels() {
    touching_pairs();
    ViewLabels out;
    for (int j = 1; j < n_; ++j) out.joint_states.push_back(joint_state(j));
    for (int j = 0; j <= n_; ++j) out.b_labels.push_back(b_label(j));
    return out;
  }

 private:
  // Point ids as in Incidences: A's vertices 0..m-1, chain vertices m..m+n.
  int A(int v) const { return v; }
  int B(int j) const { return m_ + j; }
  int next(int v) const { return int(A_.next(std::size_t(v))); }
  int prev(int v) const { return int(A_.prev(std::size_t(v))); }
  int interior_sign() const { return A_.orientation(); }  // interior on the left of each edge when +1

  P2<NT> vel(int p) const {
    if (p < m_ || fixed_[std::size_t(p - m_)]) return {NT(0), NT(0)};
    return mv_->chain_velocity[std::size_t(p - m_)];
  }
  Sgn by_mean_value(const NT& derivative) const {
    const Sgn d = Arith<NT>::sign(derivative);
    if (d == Sgn::Unknown || d == Sgn::Zero) return Sgn::Unknown;
    return mv_->side > 0 ? negate(d) : d;
  }

  // cross(Q - P, R - P) or (Q - P) . (R - P), in the scratch values (no
  // temporaries: orient and dot run for every predicate of every piece).
  const NT& pair_form(const P2<NT>& P, const P2<NT>& Q, const P2<NT>& R, bool cross) const {
    NT& v = s1_;
    v = Q.x;
    v -= P.x;
    s2_ = cross ? R.y : R.x;
    s2_ -= cross ? P.y : P.x;
    v *= s2_;
    s2_ = Q.y;
    s2_ -= P.y;
    s3_ = cross ? R.x : R.y;
    s3_ -= cross ? P.x : P.y;
    s2_ *= s3_;
    if (cross) v -= s2_;
    else v += s2_;
    return v;
  }

  // A point's exact position at the end (mv_->exact set).
  ExactPoint end_point(int p) const {
    if (p < m_) return A_.vertex(std::size_t(p));
    const std::size_t j = std::size_t(p - m_);
    return {(*mv_->exact)[2 * j], (*mv_->exact)[2 * j + 1]};
  }
  // cross(Q - P, R - P) (or the dot product) vanishes exactly at the end.
  bool exact_at_end(int p, int q, int r, bool cross) const {
    if (!mv_->exact) return false;
    const ExactPoint P = end_point(p), Q = end_point(q), R = end_point(r);
    const Rational v = cross ? Rational((Q.x - P.x) * (R.y - P.y) - (Q.y - P.y) * (R.x - P.x))
                             : Rational((Q.x - P.x) * (R.x - P.x) + (Q.y - P.y) * (R.y - P.y));
    return v == 0;
  }

  // cross(Q - P, R - P)
  Sgn orient(int p, int q, int r) const {
    if (inc_.collinear(p, q, r)) return Sgn::Zero;
    const P2<NT>&P = pts_[std::size_t(p)], &Q = pts_[std::size_t(q)], &R = pts_[std::size_t(r)];
    Sgn s = Arith<NT>::sign(pair_form(P, Q, R, /*cross=*/true));
    if (s == Sgn::Unknown && mv_ && (mv_->end->collinear(p, q, r) || exact_at_end(p, q, r, /*cross=*/true))) {
      const P2<NT> dP = vel(p), dQ = vel(q), dR = vel(r);
      NT d = (dQ.x - dP.x) * (R.y - P.y) - (dQ.y - dP.y) * (R.x - P.x) + (Q.x - P.x) * (dR.y - dP.y) -
             (Q.y - P.y) * (dR.x - dP.x);
      s = by_mean_value(d);
    }
    return s;
  }
  // (Q - apex) . (R - apex)
  Sgn dot(int apex, int q, int r) const {
    if (inc_.coincide(apex, q) || inc_.coincide(apex, r)) return Sgn::Zero;
    const P2<NT>&P = pts_[std::size_t(apex)], &Q = pts_[std::size_t(q)], &R = pts_[std::size_t(r)];
    Sgn s = Arith<NT>::sign(pair_form(P, Q, R, /*cross=*/false));
    if (s == Sgn::Unknown && mv_ &&
        (mv_->end->coincide(apex, q) || mv_->end->coincide(apex, r) || exact_at_end(apex, q, r, /*cross=*/false))) {
      const P2<NT> dP = vel(apex), dQ = vel(q), dR = vel(r);
      NT d = (dQ.x - dP.x) * (R.x - P.x) + (dQ.y - dP.y) * (R.y - P.y) + (Q.x - P.x) * (dR.x - dP.x) +
             (Q.y - P.y) * (dR.y - dP.y);
      s = by_mean_value(d);
    }
    return s;
  }
  // The segments [p, q] and [r, s] (p == q for a point) are certainly apart:
  // their bounding boxes are separated along x or y. Then no pair of their
  // elements touches or crosses: a cheap filter that needs no products.
  bool apart(int p, int q, int r, int s) const {
    const P2<NT>&P = pts_[std::size_t(p)], &Q = pts_[std::size_t(q)], &R = pts_[std::size_t(r)], &S = pts_[std::size_t(s)];
    auto below = [](const NT& a1, const NT& a2, const NT& b1, const NT& b2) {
      return Arith<NT>::less(a1, b1) && Arith<NT>::less(a1, b2) && Arith<NT>::less(a2, b1) && Arith<NT>::less(a2, b2);
    };
    return below(P.x, Q.x, R.x, S.x) || below(R.x, S.x, P.x, Q.x) || below(P.y, Q.y, R.y, S.y) || below(R.y, S.y, P.y, Q.y);
  }
  // Do p and q coincide? true / false, or nullopt when undecided.
  std::optional<bool> same_point(int p, int q) const {
    if (inc_.coincide(p, q)) return true;
    const P2<NT>&P = pts_[std::size_t(p)], &Q = pts_[std::size_t(q)];
    const Sgn sx = Arith<NT>::sign(NT(P.x - Q.x)), sy = Arith<NT>::sign(NT(P.y - Q.y));
    if (sx == Sgn::Pos || sx == Sgn::Neg || sy == Sgn::Pos || sy == Sgn::Neg) return false;
    if (sx == Sgn::Zero && sy == Sgn::Zero) return true;  // exact arithmetic only
    if (mv_ && (mv_->end->coincide(p, q) || (mv_->exact && end_point(p).x == end_point(q).x && end_point(p).y == end_point(q).y))) {
      const P2<NT> dP = vel(p), dQ = vel(q);
      if (by_mean_value(NT(dP.x - dQ.x)) != Sgn::Unknown || by_mean_value(NT(dP.y - dQ.y)) != Sgn::Unknown) return false;
    }
    return std::nullopt;
  }

  void undecided(const std::string& what) {
    if (out_.decided) out_.undecided_at = what;
    out_.decided = false;
  }
  void violation(const std::string& what) {
    if (out_.free) out_.violation = what;
    out_.free = false;
  }

  // Is x strictly inside the open segment (s, t), given x on its line?
  // true / false / nullopt.
  // (Undecided from the ends, also from x itself: on the line, x is
  // strictly between exactly when (s - x).(t - x) < 0. Next to a changing
  // end where x meets s or t, this form's derivative is the tighter one.)
  std::optional<bool> strictly_between(int x, int s, int t) const {
    const Sgn d1 = dot(s, x, t), d2 = dot(t, x, s);
    if (d1 == Sgn::Pos && d2 == Sgn::Pos) return true;
    if (d1 == Sgn::Neg || d2 == Sgn::Neg || d1 == Sgn::Zero || d2 == Sgn::Zero) return false;
    const Sgn at_x = dot(x, s, t);
    if (at_x == Sgn::Neg) return true;
    if (at_x == Sgn::Pos || at_x == Sgn::Zero) return false;
    return std::nullopt;
  }

  static Rational cross(const ExactPoint& o, const ExactPoint& a, const ExactPoint& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  }
  // The equations put chain vertex j on a fixed line that meets the closed
  // segment [a0, a1]'s line only outside the open segment (or not at all,
  // or only at a point other than `at`, when given): then j is not in the
  // open segment (not at `at`), whatever the box.
  bool excluded_from_open_edge(int j, int e) const {
    const ExactPoint &a0 = A_.vertex(std::size_t(e)), &a1 = A_.vertex(A_.next(std::size_t(e)));
    for (const auto& [u, v] : inc_.fixed_lines_through(B(j))) {
      const Rational d = (v.x - u.x) * (a1.y - a0.y) - (v.y - u.y) * (a1.x - a0.x);
      if (d == 0) {
        if (cross(a0, a1, u) != 0) return true;  // parallel to the edge's line, not on it
        continue;
      }
      // Intersection X = a0 + t (a1 - a0); in the open edge iff 0 < t < 1.
      const Rational t = ((u.x - a0.x) * (v.y - u.y) - (u.y - a0.y) * (v.x - u.x)) / -d;
      if (t <= 0 || t >= 1) return true;
    }
    return false;
  }
  // A's vertex a in the open link k needs the whole link on any line through
  // a that holds one of its ends (else a would be that end): excluded when
  // the other end is certainly off such a line.
  bool excluded_from_open_link(int v, int k) const {
    const ExactPoint& a = A_.vertex(std::size_t(v));
    for (int end : {k, k + 1}) {
      const int other = end == k ? k + 1 : k;
      for (const auto& [u, w] : inc_.fixed_lines_through(B(end))) {
        if (cross(u, w, a) != 0) continue;
        const Sgn sg = side_of_line(u, w, B(other));
        if (sg == Sgn::Pos || sg == Sgn::Neg) return true;
      }
    }
    return false;
  }
  // The sign of cross(w - u, P - u) for the fixed line through u and w;
  // next to a changing end where P reaches that line (exactly there, or by
  // the end's equations), from the mean value form.
  Sgn side_of_line(const ExactPoint& u, const ExactPoint& w, int point) const {
    const P2<NT>& P = pts_[std::size_t(point)];
    const Sgn sg = Arith<NT>::sign(NT(NT(Arith<NT>::from(w.x - u.x) * (P.y - Arith<NT>::from(u.y))) -
                                      NT(Arith<NT>::from(w.y - u.y) * (P.x - Arith<NT>::from(u.x)))));
    if (sg != Sgn::Unknown || !mv_) return sg;
    bool zero_at_end = mv_->exact && cross(u, w, end_point(point)) == 0;
    for (const auto& [a, b] : mv_->end->fixed_lines_through(point))
      zero_at_end = zero_at_end || (cross(a, b, u) == 0 && cross(a, b, w) == 0);
    if (!zero_at_end) return sg;
    const P2<NT> dP = vel(point);
    return by_mean_value(NT(NT(Arith<NT>::from(w.x - u.x) * dP.y) - NT(Arith<NT>::from(w.y - u.y) * dP.x)));
  }
  bool excluded_from_point(int j, const ExactPoint& a) const {
    for (const auto& [u, v] : inc_.fixed_lines_through(B(j)))
      if (cross(u, v, a) != 0) return true;
    return false;
  }

  void touching_pairs() {
    for (int v = 0; v < m_; ++v) {
      for (int j = 0; j <= n_; ++j) {
        if (apart(A(v), A(v), B(j), B(j))) continue;
        std::optional<bool> t = same_point(A(v), B(j));
        if (!t && excluded_from_point(j, A_.vertex(std::size_t(v)))) t = false;
        if (!t) unsure_.insert(Pc{'v', 'v', v, j});
        else if (*t) touch_.insert(Pc{'v', 'v', v, j});
      }
      for (int k = 0; k < n_; ++k) {
        // A's vertex on the open link: on its line and strictly between its ends.
        if (apart(A(v), A(v), B(k), B(k + 1))) continue;
        const Sgn o = orient(B(k), B(k + 1), A(v));
        std::optional<bool> between = strictly_between(A(v), B(k), B(k + 1));
        if (o == Sgn::Zero && between) {
          if (*between) touch_.insert(Pc{'v', 'e', v, k});
          continue;
        }
        if (o == Sgn::Pos || o == Sgn::Neg || (between && !*between) || excluded_from_open_link(v, k)) continue;
        unsure_.insert(Pc{'v', 'e', v, k});
      }
    }
    for (int e = 0; e < m_; ++e) {
      const int a0 = A(e), a1 = A(next(e));
      for (int j = 0; j <= n_; ++j) {
        if (apart(a0, a1, B(j), B(j)) || excluded_from_open_edge(j, e)) continue;
        const Sgn o = orient(a0, a1, B(j));
        std::optional<bool> between = strictly_between(B(j), a0, a1);
        if (o == Sgn::Zero && between) {
          if (*between) touch_.insert(Pc{'e', 'v', e, j});
          continue;
        }
        if (o == Sgn::Pos || o == Sgn::Neg || (between && !*between)) continue;
        unsure_.insert(Pc{'e', 'v', e, j});
      }
      for (int k = 0; k < n_; ++k) {
        // Collinear with an overlap of positive length: both link ends on the
        // edge's line, the link's projection reaching past a0 and short of a1.
        if (apart(a0, a1, B(k), B(k + 1))) continue;
        const Sgn o0 = orient(a0, a1, B(k)), o1 = orient(a0, a1, B(k + 1));
        const Sgn t0 = dot(a0, B(k), a1), t1 = dot(a0, B(k + 1), a1);  // > 0: past a0
        const Sgn u0 = dot(a1, B(k), a0), u1 = dot(a1, B(k + 1), a0);  // > 0: short of a1
        auto nonpos = [](Sgn s) { return s == Sgn::Neg || s == Sgn::Zero; };
        const bool beyond = (nonpos(t0) && nonpos(t1)) || (nonpos(u0) && nonpos(u1));
        if (o0 == Sgn::Pos || o0 == Sgn::Neg || o1 == Sgn::Pos || o1 == Sgn::Neg || beyond) continue;
        const bool overlap = (t0 == Sgn::Pos || t1 == Sgn::Pos) && (u0 == Sgn::Pos || u1 == Sgn::Pos);
        if (o0 == Sgn::Zero && o1 == Sgn::Zero && overlap) {
          touch_.insert(Pc{'e', 'e', e, k});
          continue;
        }
        return undecided("touching " + to_string(Pc{'e', 'e', e, k}));  // (a line contact is never covered)
      }
    }
  }

  // A chain vertex bounding link k is convex relative to A at the line
  // contact with edge e: an end of the chain, a straight joint, or a joint
  // whose other link turns away from A's side of e.
  std::optional<bool> chain_vertex_convex(int j, int k, int e) {
    if (j == 0 || j == n_) return true;
    const int other = j == k ? j - 1 : j + 1;  // the far end of the other link at j
    const Sgn s = orient(A(e), A(next(e)), B(other));
    if (s == Sgn::Zero) return true;
    if (s == Sgn::Unknown) return std::nullopt;
    return (s == Sgn::Pos ? 1 : -1) != interior_sign();
  }

  // Principal = touching and not covered by a line contact. A pair whose
  // touching is undecided is tolerated when a line contact would cover it
  // (it does not change the CF either way). A chain vertex's concavity is
  // asked for only when a pair at it could be covered (a joint turning
  // through straight elsewhere changes nothing).
  void principal() {
    std::set<Pc> covered;
    for (const Pc& ee : touch_) {
      if (!ee.ee()) continue;
      const int e = ee.a, k = ee.b;
      std::vector<std::pair<char, int>> a_side{{'e', e}}, b_side{{'e', k}};
      for (int v : {e, next(e)})
        if (A_.vertex_convex(std::size_t(v))) a_side.push_back({'v', v});
      auto pair_at = [&](int j) {
        for (const auto& [ka, ia] : a_side)
          if (touch_.count(Pc{ka, 'v', ia, j}) || unsure_.count(Pc{ka, 'v', ia, j})) return true;
        return false;
      };
      for (int j : {k, k + 1}) {
        if (!pair_at(j)) continue;
        std::optional<bool> convex = chain_vertex_convex(j, k, e);
        if (!convex) return undecided("concavity of chain vertex v" + std::to_string(j));
        if (*convex) b_side.push_back({'v', j});
      }
      for (const auto& [ka, ia] : a_side)
        for (const auto& [kb, ib] : b_side)
          if (!(ka == 'e' && kb == 'e')) covered.insert(Pc{ka, kb, ia, ib});
    }
    for (const Pc& pc : unsure_) {
      if (!covered.count(pc)) return undecided("touching " + to_string(pc));
    }
    possibly_touching_ = touch_;
    possibly_touching_.insert(unsure_.begin(), unsure_.end());
    for (const Pc& pc : touch_)
      if (!covered.count(pc)) out_.cf.insert(pc);
  }

  bool interior(Sgn s) const { return (s == Sgn::Pos && interior_sign() > 0) || (s == Sgn::Neg && interior_sign() < 0); }
  bool exterior_or_on(Sgn s) const { return s == Sgn::Zero || (s != Sgn::Unknown && !interior(s)); }

  // Three-valued logic for the penetration tests.
  enum class Tri { False, True, Unknown };
  static Tri tri_and(Tri a, Tri b) {
    if (a == Tri::False || b == Tri::False) return Tri::False;
    return a == Tri::True && b == Tri::True ? Tri::True : Tri::Unknown;
  }
  static Tri tri_or(Tri a, Tri b) {
    if (a == Tri::True || b == Tri::True) return Tri::True;
    return a == Tri::False && b == Tri::False ? Tri::False : Tri::Unknown;
  }
  Tri strictly_interior(Sgn s) const {
    if (s == Sgn::Unknown) return Tri::Unknown;
    return interior(s) ? Tri::True : Tri::False;
  }
  // The direction from A's vertex v towards x points strictly into A's
  // interior at v: inside both edge half-planes at a convex vertex, inside
  // either at a reflex one.
  Tri into_interior_at(int v, int x) const {
    const Tri left_of_next = strictly_interior(orient(A(v), A(next(v)), x));
    const Tri left_of_prev = strictly_interior(orient(A(prev(v)), A(v), x));
    return A_.vertex_convex(std::size_t(v)) ? tri_and(left_of_next, left_of_prev) : tri_or(left_of_next, left_of_prev);
  }
  static Tri sign_is(Sgn s, Sgn expected) { return s == Sgn::Unknown ? Tri::Unknown : s == expected ? Tri::True : Tri::False; }
  template <class F>
  static Tri tri_and_then(Tri a, F&& b) {
    if (a == Tri::False) return Tri::False;
    const Tri second = b();
    return a == Tri::True ? second : (second == Tri::False ? Tri::False : Tri::Unknown);
  }

  // Joint vj: turn = cross(u, w) with u = pj - p(j-1), w = p(j+1) - pj,
  // and u . w, whose sign is that of -dot(pj; p(j-1), p(j+1)): a turn to
  // the left (+) or right (-), acute when u . w < 0 (++ / --), straight
  // (0) or folded back (fold) when there is no turn.
  std::string joint_state(int j) const {
    const Sgn turn = orient(B(j - 1), B(j), B(j + 1));
    const Sgn d = dot(B(j), B(j - 1), B(j + 1));
    if (turn == Sgn::Unknown || d == Sgn::Unknown) return "?";
    if (turn == Sgn::Zero) return d == Sgn::Neg ? "0" : "fold";
    const bool acute = d == Sgn::Pos;
    if (turn == Sgn::Pos) return acute ? "++" : "+";
    return acute ? "--" : "-";
  }
  // Chain vertex j's label at the A element it touches (one at most: a
  // simple polygon's vertices and open edges are disjoint). The chain's
  // ends, a vertex on an edge or at a reflex corner of A are convex; at a
  // convex corner v of A, concave when both of A's edges at v lie in the
  // chain's closed wedge at j (spanned by p(j-1) - v and p(j+1) - v).
  std::string b_label(int j) const {
    for (const std::set<Pc>* pairs : {&touch_, &unsure_})
      for (const Pc& pc : *pairs) {
        if (pc.kind_b != 'v' || pc.b != j) continue;
        if (pairs == &unsure_) return "undecided";
        if (j == 0 || j == n_ || pc.kind_a != 'v' || !A_.vertex_convex(std::size_t(pc.a))) return "convex";
        const int o = A(pc.a), back = B(j - 1), fwd = B(j + 1);
        const Sgn wedge = orient(o, back, fwd);
        if (wedge == Sgn::Unknown) return "undecided";
        if (wedge == Sgn::Zero) return "convex";  // a straight or folded joint
        auto in_closed_wedge = [&](int x) {
          const Sgn c1 = orient(o, back, x), c2 = orient(o, x, fwd);
          const Tri strictly = tri_and(sign_is(c1, wedge), sign_is(c2, wedge));
          const Tri on_back = tri_and_then(sign_is(c1, Sgn::Zero), [&] { return sign_is(dot(o, back, x), Sgn::Pos); });
          const Tri on_fwd = tri_and_then(sign_is(c2, Sgn::Zero), [&] { return sign_is(dot(o, x, fwd), Sgn::Pos); });
          return tri_or(strictly, tri_or(on_back, on_fwd));
        };
        const Tri concave = tri_and_then(in_closed_wedge(A(next(pc.a))), [&] { return in_closed_wedge(A(prev(pc.a))); });
        return concave == Tri::Unknown ? "undecided" : concave == Tri::True ? "concave" : "convex";
      }
    return "no contact";
  }

  void settle(Tri enters, const Pc& pc, const std::string& what) {
    if (enters == Tri::True) violation(what);
    else if (enters == Tri::Unknown) undecided("penetration at " + to_string(pc));
  }

  // At each touching pair, the chain does not enter A locally.
  void local_non_penetration() {
    for (const Pc& pc : possibly_touching_) {
      if (pc.kind_a == 'v' && pc.kind_b == 'e') {
        // A's vertex inside a link: neither half of the link points into A there.
        const int v = pc.a, k = pc.b;
        settle(tri_or(into_interior_at(v, B(k)), into_interior_at(v, B(k + 1))), pc,
               "link e" + std::to_string(k) + " enters A at v" + std::to_string(v));
      } else if (pc.kind_a == 'e' && pc.kind_b == 'v') {
        // A chain vertex inside an edge: its links go to the exterior side or along the edge.
        const int e = pc.a, j = pc.b;
        for (int o : {j - 1, j + 1}) {
          if (o < 0 || o > n_) continue;
          settle(strictly_interior(orient(A(e), A(next(e)), B(o))), pc,
                 "a link at chain vertex v" + std::to_string(j) + " enters A across e" + std::to_string(e));
        }
      } else if (pc.kind_a == 'v' && pc.kind_b == 'v') {
        // A chain vertex at A's vertex: no link points into A's interior angle there.
        const int v = pc.a, j = pc.b;
        for (int o : {j - 1, j + 1}) {
          if (o < 0 || o > n_) continue;
          settle(into_interior_at(v, B(o)), pc, "a link at chain vertex v" + std::to_string(j) + " enters A at v" + std::to_string(v));
        }
      }
    }
  }

  // Proper crossings of a link with an edge: both pairs strictly on opposite
  // sides (a zero is a touching pair, checked locally above).
  Tri strictly_opposite(Sgn a, Sgn b) const {
    if (a == Sgn::Zero || b == Sgn::Zero) return Tri::False;
    if (a == Sgn::Unknown || b == Sgn::Unknown) return Tri::Unknown;
    return a != b ? Tri::True : Tri::False;
  }
  // Edge e and link k cannot cross properly when the equations hold an end
  // of the link on a fixed line that has the link's other end strictly on
  // one side and both of the edge's vertices on the closed other side: the
  // link meets that line only at its end, the edge lies in the other closed
  // half-plane.
  bool separated(int e, int k) const {
    const ExactPoint &a0 = A_.vertex(std::size_t(e)), &a1 = A_.vertex(A_.next(std::size_t(e)));
    for (int end : {k, k + 1}) {
      const int other = B(end == k ? k + 1 : k);
      for (const auto& line : inc_.fixed_lines_through(B(end))) {
        const ExactPoint &u = line.first, &w = line.second;  // (not structured bindings: clang before 16 cannot capture those)
        const Sgn side = side_of_line(u, w, other);
        if (side != Sgn::Pos && side != Sgn::Neg) continue;
        auto closed_other_side = [&](const ExactPoint& v) {
          const Rational c = cross(u, w, v);
          return c == 0 || (c > 0) != (side == Sgn::Pos);
        };
        if (closed_other_side(a0) && closed_other_side(a1)) return true;
      }
    }
    return false;
  }
  void crossings() {
    for (int e = 0; e < m_; ++e) {
      for (int k = 0; k < n_; ++k) {
        if (apart(A(e), A(next(e)), B(k), B(k + 1)) || separated(e, k)) continue;
        const Tri crosses =
            tri_and(strictly_opposite(orient(A(e), A(next(e)), B(k)), orient(A(e), A(next(e)), B(k + 1))),
                    strictly_opposite(orient(B(k), B(k + 1), A(e)), orient(B(k), B(k + 1), A(next(e)))));
        if (crosses == Tri::True) violation("link e" + std::to_string(k) + " crosses edge e" + std::to_string(e) + " of A");
        else if (crosses == Tri::Unknown) undecided("crossing of link e" + std::to_string(k) + " and edge e" + std::to_string(e));
      }
    }
  }

  // The side of A's vertex v relative to the line through chain vertex j
  // along (1, r): the sign of (v.y - P.y) - r (v.x - P.x); next to a
  // changing end where P reaches v, from the mean value form.
  Sgn ray_side(int j, int v, int r) const {
    const P2<NT>&P = pts_[std::size_t(B(j))], &a = pts_[std::size_t(A(v))];
    const NT rr(r);
    const Sgn sg = Arith<NT>::sign(NT((a.y - P.y) - rr * (a.x - P.x)));
    if (sg != Sgn::Unknown || !mv_) return sg;
    const bool meet = mv_->end->coincide(B(j), A(v)) ||
                      (mv_->exact && end_point(B(j)).x == end_point(A(v)).x && end_point(B(j)).y == end_point(A(v)).y);
    if (!meet) return sg;
    const P2<NT> dP = vel(B(j));
    return by_mean_value(NT(rr * dP.x - dP.y));
  }

  // Is chain vertex j strictly outside A? Ray casting along (1, r) for a few
  // integer slopes r until every crossing is decided.
  std::optional<bool> strictly_outside(int j) {
    for (int r : {0, 1, -1, 2, -2, 3, 5, -7}) {
      int crossings = 0;
      bool decided = true;
      for (int e = 0; e < m_ && decided; ++e) {
        // sides of A's vertices e and e + 1 relative to the ray's line: cross(d, a - P), d = (1, r)
        const Sgn s0 = ray_side(j, e, r), s1 = ray_side(j, next(e), r);
        if (s0 == Sgn::Unknown || s1 == Sgn::Unknown || s0 == Sgn::Zero || s1 == Sgn::Zero) {
          decided = false;
          break;
        }
        if (s0 == s1) continue;
        // Where along the ray: f(P + t d) = f(P) + t cross(a1 - a0, d), f = cross(a1 - a0, . - a0)
        // (f(P) is an orientation: next to a changing end its sign may come from the mean value form).
        const ExactPoint &e0 = A_.vertex(std::size_t(e)), &e1 = A_.vertex(A_.next(std::size_t(e)));
        const Sgn sp = orient(A(e), A(next(e)), B(j));
        const Sgn sd = Arith<Rational>::sign(Rational((e1.x - e0.x) * r - (e1.y - e0.y)));
        if (sp == Sgn::Unknown || sd == Sgn::Unknown || sp == Sgn::Zero || sd == Sgn::Zero) {
          decided = false;
          break;
        }
        if (sp != sd) ++crossings;  // the root t = -f(P)/cross(..) is positive
      }
      if (decided) return crossings % 2 == 0;
    }
    return std::nullopt;
  }

  void containment() {
    // A link that touches nothing and crosses nothing is inside or outside A
    // as a whole: one of its ends decides.
    for (int k = 0; k < n_; ++k) {
      bool touches = false;
      for (const Pc& pc : possibly_touching_) {
        if ((pc.kind_b == 'e' && pc.b == k) || (pc.kind_b == 'v' && (pc.b == k || pc.b == k + 1))) touches = true;
      }
      if (touches) continue;
      // Either end decides (the link is wholly in or out); one may lie too
      // close to A's boundary for the ray test, so try both.
      std::optional<bool> outside = strictly_outside(k);
      if (!outside) outside = strictly_outside(k + 1);
      if (!outside) undecided("inside test of link e" + std::to_string(k));
      else if (!*outside) violation("link e" + std::to_string(k) + " lies inside A");
    }
  }

  void self_contact() {
    auto same_or_on_strict = [](Sgn a, Sgn b) { return (a == Sgn::Pos && b == Sgn::Pos) || (a == Sgn::Neg && b == Sgn::Neg); };
    for (int k = 0; k < n_; ++k) {
      for (int l = k + 2; l < n_; ++l) {
        const Sgn s1 = orient(B(k), B(k + 1), B(l)), s2 = orient(B(k), B(k + 1), B(l + 1));
        const Sgn t1 = orient(B(l), B(l + 1), B(k)), t2 = orient(B(l), B(l + 1), B(k + 1));
        if (!same_or_on_strict(s1, s2) && !same_or_on_strict(t1, t2)) {
          undecided("links e" + std::to_string(k) + " and e" + std::to_string(l) + " not proven apart");
        }
      }
    }
    for (int j = 1; j < n_; ++j) {
      // Adjacent links fold onto each other when they point the same way from
      // the joint (an acute angle there) and are collinear.
      const Sgn d = dot(B(j), B(j - 1), B(j + 1));
      if (d == Sgn::Neg) continue;
      const Sgn o = orient(B(j - 1), B(j), B(j + 1));
      if (o == Sgn::Pos || o == Sgn::Neg) continue;
      if (o == Sgn::Zero && (d == Sgn::Pos || d == Sgn::Zero)) violation("links fold at joint v" + std::to_string(j));
      else undecided("fold at joint v" + std::to_string(j));
    }
  }

  void joint_limits() {
    if (!scene_.chain.has_joint_limits()) return;
    for (int j = 1; j < n_; ++j) {
      const JointLimit& lim = scene_.chain.joint_limit(std::size_t(j));
      // Cheap and trig-free first: a turn of less than 90 degrees either way
      // (u . w > 0) is inside limits that reach 90 degrees on both sides.
      if (lim.lo_deg <= -90 && lim.hi_deg >= 90 && dot(B(j), B(j + 1), B(j - 1)) == Sgn::Neg) continue;
      // theta = atan2(cross(u, w), u . w), u = p_j - p_(j-1), w = p_(j+1) - p_j:
      // the two components in NT (over a path piece's forms, their
      // variation along the piece stays tied to s), then atan2 in MPFI.
      const P2<NT>&p0 = pts_[std::size_t(B(j - 1))], &p1 = pts_[std::size_t(B(j))], &p2 = pts_[std::size_t(B(j + 1))];
      const NT ux = NT(p1.x - p0.x), uy = NT(p1.y - p0.y), wx = NT(p2.x - p1.x), wy = NT(p2.y - p1.y);
      const MpfiInterval theta = atan2(Arith<NT>::to_mpfi(NT(NT(ux * wy) - NT(uy * wx))),
                                       Arith<NT>::to_mpfi(NT(NT(ux * wx) + NT(uy * wy))));
      const int bits = int(theta.precision());
      const MpfiInterval deg = MpfiInterval::pi(bits) / MpfiInterval(Rational(180), bits);
      const MpfiInterval lo = MpfiInterval(lim.lo_deg, bits) * deg, hi = MpfiInterval(lim.hi_deg, bits) * deg;
      if (theta.lower() > lo.upper() && theta.upper() < hi.lower()) continue;
      if (theta.upper() < lo.lower() || theta.lower() > hi.upper()) violation("joint v" + std::to_string(j) + " outside its limits");
      else undecided("joint limit at v" + std::to_string(j));
    }
  }

  void freeness() {
    local_non_penetration();
    crossings();
    containment();
    self_contact();
    joint_limits();
  }

  const Scene& scene_;
  const Polygon& A_;
  const Incidences& inc_;
  std::vector<bool> fixed_;  // per chain vertex: at an exact position by the equations
  const MeanValueEnd<NT>* mv_;
  int m_, n_;
  std::vector<P2<NT>> pts_;
  mutable NT s1_, s2_, s3_;         // scratch values of orient() and dot() (no temporaries)
  std::set<Pc> touch_;              // certainly touching
  std::set<Pc> unsure_;             // touching undecided
  std::set<Pc> possibly_touching_;  // both, once the unsure ones are known to be covered
  ClassificationResult out_;
};

template <class NT>
ClassificationResult classify_configuration(const Scene& scene, const Incidences& inc, const std::vector<NT>& coords,
                                            const MeanValueEnd<NT>* mv = nullptr) {
  return Classifier<NT>(scene, inc, coords, mv).run();
}

template <class NT>
ViewLabels view_labels(const Scene& scene, const Incidences& inc, const std::vector<NT>& coords) {
  return Classifier<NT>(scene, inc, coords, nullptr).labels();
}

}  // namespace csgen::proofs
