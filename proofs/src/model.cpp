#include "model.h"


#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include <array>
#include <cctype>

namespace csgen::proofs {

std::string to_string(const Pc& pc) {
  return std::string(1, pc.kind_a) + std::to_string(pc.a) + "-" + std::string(1, pc.kind_b) + std::to_string(pc.b);
}

std::string to_string(const std::set<Pc>& cf) {
  std::string s = "{";
  for (const Pc& pc : cf) s += (s.size() > 1 ? ", " : "") + to_string(pc);
  return s + "}";
}

std::optional<Pc> parse_pc(const std::string& text, const Scene& scene) {
  // <v|e><digits>-<v|e><digits>, indices within the scene.
  auto element = [](const std::string& s, std::size_t& at, char& kind, int& index) {
    if (at >= s.size() || (s[at] != 'v' && s[at] != 'e')) return false;
    kind = s[at++];
    const std::size_t start = at;
    while (at < s.size() && std::isdigit(static_cast<unsigned char>(s[at])) && at - start < 6) ++at;
    if (at == start) return false;
    index = std::stoi(s.substr(start, at - start));
    return true;
  };
  Pc pc;
  std::size_t at = 0;
  if (text.size() > 20 || !element(text, at, pc.kind_a, pc.a) || at >= text.size() || text[at++] != '-' ||
      !element(text, at, pc.kind_b, pc.b) || at != text.size()) {
    return std::nullopt;
  }
  const int m = int(scene.polygon.size()), links = int(scene.chain.links());
  if (pc.a >= m) return std::nullopt;
  if (pc.b > (pc.kind_b == 'v' ? links : links - 1)) return std::nullopt;
  return pc;
}

namespace {

Poly x_of(int j) { return Poly::variable(2 * j); }
Poly y_of(int j) { return Poly::variable(2 * j + 1); }
Poly c(const Rational& v) { return Poly::constant(v); }

}  // namespace

namespace {

// The (vertex, edge) pairs of A with the vertex exactly on the edge's line,
// not one of its ends. Each cross product is first bounded in intervals
// (most are far from zero) and computed exactly only when that cannot
// decide. (Quadratic in A's size: about 1 s per million pairs.)
// f scaled to a leading coefficient 1, written out: proportional
// polynomials (f = lambda g, lambda != 0) and only they share it.
std::string monic_key(const Poly& f) {
  if (f.is_zero()) return "0";
  Poly g = f;
  g *= Rational(1) / f.terms()[0].c;
  return g.to_string();
}

std::vector<std::pair<int, int>> vertices_on_edge_lines(const Polygon& A) {
  // Every (vertex, edge) pair: m^2 sign tests, so a static filter in
  // doubles first, exact rationals where it cannot tell.
  //
  // The filter's bound: each coordinate's double x' = mpq_get_d(x) is x
  // truncated, |x' - x| < 2^-52 |x| <= 2^-52 M with M the largest |x'|
  // (rounded up below). A difference of two of them is off by at most
  // 2 2^-52 M before and 2^-53 (2M) after its rounding: 3 2^-52 M, and at
  // most 2M (1 + 2^-52) in size. A product of two differences is then off by
  // at most 2 (2M) (3 2^-52 M) + 2^-53 4M^2 (1 + 2^-50) < 14 2^-52 M^2, the
  // cross product of two such, with its own rounding of at most
  // 2^-53 8M^2 (1 + 2^-50), by less than 33 2^-52 M^2. A computed |cross|
  // above 64 2^-52 M^2 is therefore certainly not zero. (Below 2^-400, M
  // would let underflow in: no filter.)
  const int m = int(A.size());
  std::vector<double> x(static_cast<std::size_t>(m)), y(static_cast<std::size_t>(m));
  double M = 0;
  for (int v = 0; v < m; ++v) {
    x[std::size_t(v)] = A.vertex(std::size_t(v)).x.get_d();
    y[std::size_t(v)] = A.vertex(std::size_t(v)).y.get_d();
    M = std::max({M, std::abs(x[std::size_t(v)]), std::abs(y[std::size_t(v)])});
  }
  M *= 1 + std::ldexp(1.0, -40);
  const bool filter = M > std::ldexp(1.0, -400) && M < std::ldexp(1.0, 400);
  const double bound = std::ldexp(64.0, -52) * M * M * (1 + std::ldexp(1.0, -40));
  std::vector<std::pair<int, int>> out;
  for (int e = 0; e < m; ++e) {
    const int b = int(A.next(std::size_t(e)));
    const double ux = x[std::size_t(b)] - x[std::size_t(e)], uy = y[std::size_t(b)] - y[std::size_t(e)];
    for (int v = 0; v < m; ++v) {
      if (v == e || v == b) continue;
      const double cross = ux * (y[std::size_t(v)] - y[std::size_t(e)]) - uy * (x[std::size_t(v)] - x[std::size_t(e)]);
      if (filter && std::abs(cross) > bound) continue;
      const ExactPoint &a0 = A.vertex(std::size_t(e)), &a1 = A.vertex(std::size_t(b)), &p = A.vertex(std::size_t(v));
      if ((a1.x - a0.x) * (p.y - a0.y) - (a1.y - a0.y) * (p.x - a0.x) == 0) out.push_back({v, e});
    }
  }
  return out;
}

}  // namespace

Catalogue::Catalogue(const Scene& scene) : scene_(&scene), a_on_lines_(vertices_on_edge_lines(scene.polygon)) {
  const Polygon& A = scene.polygon;
  const int m = int(A.size()), links = int(scene.chain.links());
  for (int k = 0; k < links; ++k) all_.push_back(lengths()[std::size_t(k)]);
  for (int e = 0; e < m; ++e) {
    const ExactPoint &a0 = A.vertex(std::size_t(e)), &a1 = A.vertex(A.next(std::size_t(e)));
    for (int j = 0; j <= links; ++j) {
      // cross(a1 - a0, p_j - a0)
      Poly f = c(a1.x - a0.x) * (y_of(j) - c(a0.y)) - c(a1.y - a0.y) * (x_of(j) - c(a0.x));
      all_.push_back({Fact::Kind::ChainOnEdgeLine, j, e, 0, Rational(0), f});
    }
  }
  for (int a = 0; a < m; ++a) {
    const ExactPoint& v = A.vertex(std::size_t(a));
    for (int k = 0; k < links; ++k) {
      // cross(p_{k+1} - p_k, a - p_k)
      Poly f = (x_of(k + 1) - x_of(k)) * (c(v.y) - y_of(k)) - (y_of(k + 1) - y_of(k)) * (c(v.x) - x_of(k));
      all_.push_back({Fact::Kind::AVertexOnLink, a, k, 0, Rational(0), f});
      // (a - p_k).(p_{k+1} - p_k), = 0 at p_k and = l_k^2 at p_{k+1}
      Poly d = (c(v.x) - x_of(k)) * (x_of(k + 1) - x_of(k)) + (c(v.y) - y_of(k)) * (y_of(k + 1) - y_of(k));
      all_.push_back({Fact::Kind::AVertexAtLinkEnd, a, k, k, Rational(0), d});
      all_.push_back({Fact::Kind::AVertexAtLinkEnd, a, k, k + 1, Rational(0), d - c(scene.chain.length_squared(std::size_t(k)))});
    }
  }
  for (int e = 0; e < m; ++e) {
    const ExactPoint &a0 = A.vertex(std::size_t(e)), &a1 = A.vertex(A.next(std::size_t(e)));
    for (int k = 0; k < links; ++k) {
      // cross(a1 - a0, p_{k+1} - p_k)  (the parallel facts)
      Poly f = c(a1.x - a0.x) * (y_of(k + 1) - y_of(k)) - c(a1.y - a0.y) * (x_of(k + 1) - x_of(k));
      all_.push_back({Fact::Kind::LinkParallelToEdge, k, e, 0, Rational(0), f});
    }
    for (int j = 0; j <= links; ++j) {
      // (p_j - a0).(a1 - a0), = 0 at a0 and = |e|^2 at a1
      Poly d = (x_of(j) - c(a0.x)) * c(a1.x - a0.x) + (y_of(j) - c(a0.y)) * c(a1.y - a0.y);
      all_.push_back({Fact::Kind::ChainAtEdgeEnd, j, e, e, Rational(0), d});
      all_.push_back({Fact::Kind::ChainAtEdgeEnd, j, e, int(A.next(std::size_t(e))), Rational(0), d - c(A.edge_length_squared(std::size_t(e)))});
    }
  }
  for (std::size_t k = 0; k < all_.size(); ++k) {
    by_monic_[monic_key(all_[k].poly)].push_back(k);
    by_kind_.emplace(std::tuple{int(all_[k].kind), all_[k].p, all_[k].q}, k);
  }
  for (int v = 0; v < m; ++v) a_by_position_.emplace(std::pair{A.vertex(std::size_t(v)).x, A.vertex(std::size_t(v)).y}, v);
}

std::optional<int> Catalogue::a_vertex_at(const ExactPoint& p) const {
  auto it = a_by_position_.find({p.x, p.y});
  if (it == a_by_position_.end()) return std::nullopt;
  return it->second;
}

Poly link_length_equation(const Scene& scene, int k) {
  Poly dx = x_of(k + 1) - x_of(k), dy = y_of(k + 1) - y_of(k);
  return dx * dx + dy * dy - c(scene.chain.length_squared(std::size_t(k)));
}

std::vector<Fact> Catalogue::lengths() const {
  std::vector<Fact> out;
  for (int k = 0; k < int(scene_->chain.links()); ++k)
    out.push_back({Fact::Kind::Length, k, 0, 0, Rational(0), link_length_equation(*scene_, k)});
  return out;
}

std::vector<Fact> Catalogue::of_pc(const Pc& pc) const {
  auto find = [&](Fact::Kind kind, int p, int q) {
    auto it = by_kind_.find({int(kind), p, q});
    if (it == by_kind_.end()) throw std::logic_error("catalogue: missing fact");
    return all_[it->second];
  };
  if (pc.kind_a == 'v' && pc.kind_b == 'v') {
    const ExactPoint& v = scene_->polygon.vertex(std::size_t(pc.a));
    return {{Fact::Kind::ChainXAt, pc.b, 0, 0, v.x, x_of(pc.b) - c(v.x)}, {Fact::Kind::ChainYAt, pc.b, 0, 0, v.y, y_of(pc.b) - c(v.y)}};
  }
  if (pc.kind_a == 'v') return {find(Fact::Kind::AVertexOnLink, pc.a, pc.b)};
  if (pc.kind_b == 'v') return {find(Fact::Kind::ChainOnEdgeLine, pc.b, pc.a)};
  return {find(Fact::Kind::ChainOnEdgeLine, pc.b, pc.a), find(Fact::Kind::ChainOnEdgeLine, pc.b + 1, pc.a)};
}

std::vector<Fact> Catalogue::recognise(const Poly& f) const {
  std::vector<Fact> out;
  // A pin: c1 x + c0 in one chain coordinate.
  const auto& t = f.terms();
  if (!t.empty() && t.size() <= 2) {
    const Term* lin = nullptr;
    Rational c0(0);
    bool ok = true;
    for (const Term& term : t) {
      if (term.i < 0) c0 = term.c;
      else if (term.j < 0 && !lin) lin = &term;
      else ok = false;
    }
    if (ok && lin) {
      const int v = lin->i;
      out.push_back(Fact{v % 2 == 0 ? Fact::Kind::ChainXAt : Fact::Kind::ChainYAt, v / 2, 0, 0, -c0 / lin->c, f});
    }
  }
  if (f.is_zero()) return out;
  if (auto it = by_monic_.find(monic_key(f)); it != by_monic_.end())
    for (std::size_t k : it->second) out.push_back(all_[k]);
  return out;
}

// ------------------------------------------------------------- incidences

Incidences::Incidences(const Scene& scene, const Catalogue& catalogue)
    : scene_(&scene), catalogue_(&catalogue), m_(int(scene.polygon.size())), n_(int(scene.chain.links())) {
  for (const auto& [v, e] : catalogue.a_vertices_on_edge_lines()) on_.insert({v, e});
  const int points = m_ + n_ + 1, lines = m_ + n_;
  for (int p = 0; p < points; ++p) point_parent_.push_back(p);
  for (int l = 0; l < lines; ++l) line_parent_.push_back(l);
  x_.resize(std::size_t(points));
  y_.resize(std::size_t(points));
  length_known_.assign(std::size_t(n_), false);
  for (int v = 0; v < m_; ++v) {
    x_[std::size_t(v)] = scene.polygon.vertex(std::size_t(v)).x;
    y_[std::size_t(v)] = scene.polygon.vertex(std::size_t(v)).y;
    on_.insert({v, v});                                        // on its edge e_v ...
    on_.insert({v, int(scene.polygon.prev(std::size_t(v)))});  // ... and on e_(v-1)
  }
  for (int k = 0; k < n_; ++k) {
    on_.insert({chain_point(k), m_ + k});
    on_.insert({chain_point(k + 1), m_ + k});
  }
}

int Incidences::find_point(int p) const {
  while (point_parent_[std::size_t(p)] != p) p = point_parent_[std::size_t(p)] = point_parent_[std::size_t(point_parent_[std::size_t(p)])];
  return p;
}
int Incidences::find_line(int l) const {
  while (line_parent_[std::size_t(l)] != l) l = line_parent_[std::size_t(l)] = line_parent_[std::size_t(line_parent_[std::size_t(l)])];
  return l;
}

bool Incidences::union_points(int p, int q) {
  p = find_point(p);
  q = find_point(q);
  if (p == q) return false;
  if (q < p) std::swap(p, q);  // A's vertices stay roots
  indexed_ = false;
  point_parent_[std::size_t(q)] = p;
  if (!x_[std::size_t(p)]) x_[std::size_t(p)] = x_[std::size_t(q)];
  if (!y_[std::size_t(p)]) y_[std::size_t(p)] = y_[std::size_t(q)];
  return true;
}

bool Incidences::union_lines(int l, int k) {
  l = find_line(l);
  k = find_line(k);
  if (l == k) return false;
  if (k < l) std::swap(l, k);
  indexed_ = false;
  line_parent_[std::size_t(k)] = l;
  return true;
}

void Incidences::add_apart(int p, int q) {
  tabulated_ = false;
  apart_.push_back({p, q});
}

void Incidences::add_off_line(int p, int l) {
  tabulated_ = false;
  off_.push_back({p, l});
}

void Incidences::add(const Fact& f) {
  tabulated_ = false;  // close() again before asking
  indexed_ = false;
  switch (f.kind) {
    case Fact::Kind::Length: length_known_[std::size_t(f.p)] = true; break;
    case Fact::Kind::LinkParallelToEdge: parallel_.insert({m_ + f.p, f.q}); break;
    case Fact::Kind::AVertexAtLinkEnd:
    case Fact::Kind::ChainAtEdgeEnd: at_end_.push_back(f); break;
    case Fact::Kind::ChainOnEdgeLine: on_.insert({find_point(chain_point(f.p)), find_line(f.q)}); break;
    case Fact::Kind::AVertexOnLink: on_.insert({find_point(a_point(f.p)), find_line(m_ + f.q)}); break;
    case Fact::Kind::ChainXAt:
    case Fact::Kind::ChainYAt: {
      const bool is_x = f.kind == Fact::Kind::ChainXAt;
      auto& coordinate = (is_x ? x_ : y_)[std::size_t(find_point(chain_point(f.p)))];
      if (!coordinate) coordinate = f.value;
      // x = c (y = c) is also "on the line of every edge of A along x = c (y = c)".
      for (int e = 0; e < m_; ++e) {
        const ExactPoint &a0 = scene_->polygon.vertex(std::size_t(e)), &a1 = scene_->polygon.vertex(scene_->polygon.next(std::size_t(e)));
        if (is_x ? (a0.x == f.value && a1.x == f.value) : (a0.y == f.value && a1.y == f.value)) {
          on_.insert({find_point(chain_point(f.p)), find_line(e)});
        }
      }
      break;
    }
  }
}

std::optional<ExactPoint> Incidences::position(int p) const {
  p = find_point(p);
  if (x_[std::size_t(p)] && y_[std::size_t(p)]) return ExactPoint{*x_[std::size_t(p)], *y_[std::size_t(p)]};
  return std::nullopt;
}

bool Incidences::on_line(int point_class, int line_class) const {
  return on_.count({find_point(point_class), find_line(line_class)}) > 0;
}

std::optional<std::pair<ExactPoint, ExactPoint>> Incidences::fixed_line(int line_class) const {
  std::vector<ExactPoint> fixed;
  auto consider = [&](int p) -> std::optional<std::pair<ExactPoint, ExactPoint>> {
    if (auto pos = position(p)) {
      for (const auto& f : fixed)
        if (!(f.x == pos->x && f.y == pos->y)) return std::make_pair(f, *pos);
      fixed.push_back(*pos);
    }
    return std::nullopt;
  };
  if (indexed_) {
    for (int p : points_of_[std::size_t(find_line(line_class))])
      if (auto two = consider(p)) return two;
    return std::nullopt;
  }
  for (const auto& [p, l] : on_)
    if (find_line(l) == find_line(line_class))
      if (auto two = consider(p)) return two;
  return std::nullopt;
}

const ExactPoint* Incidences::cached_position(int p) const {
  if (caches_ready_) {
    const auto& c = pos_cache_[std::size_t(find_point(p))];
    return c ? &*c : nullptr;
  }
  scratch_positions_.push_back(position(p));  // (only before tabulation)
  return scratch_positions_.back() ? &*scratch_positions_.back() : nullptr;
}

const std::pair<ExactPoint, ExactPoint>* Incidences::cached_fixed_line(int l) const {
  if (caches_ready_) {
    const auto& c = line_cache_[std::size_t(l)];
    return c ? &*c : nullptr;
  }
  scratch_lines_.push_back(fixed_line(l));
  return scratch_lines_.back() ? &*scratch_lines_.back() : nullptr;
}

void Incidences::close() {
  tabulated_ = false;
  caches_ready_ = false;
  close_rules();
  index();
  points_ = m_ + n_ + 1;
  // Caches first: positions and fixed lines, per point and per line.
  pos_cache_.assign(std::size_t(points_), std::nullopt);
  for (int p = 0; p < points_; ++p) pos_cache_[std::size_t(p)] = position(p);
  line_cache_.assign(std::size_t(m_ + n_), std::nullopt);
  for (int l = 0; l < m_ + n_; ++l) line_cache_[std::size_t(l)] = fixed_line(l);
  caches_ready_ = true;
  // Points coincide exactly when they are one class: the closure has joined
  // every two at one exact position (A's vertices are distinct).
  root_.assign(std::size_t(points_), 0);
  for (int p = 0; p < points_; ++p) root_[std::size_t(p)] = find_point(p);
  collinear_known_.clear();
  lines_through_.assign(std::size_t(n_ + 1), {});
  for (int j = 0; j <= n_; ++j) lines_through_[std::size_t(j)] = fixed_lines_through_uncached(chain_point(j));
  tabulated_ = true;  // coincide() from root_ from here on; collinear() remembers what it was asked
}

void Incidences::index() {
  const int points = m_ + n_ + 1, lines = m_ + n_;
  lines_of_.assign(std::size_t(points), {});
  points_of_.assign(std::size_t(lines), {});
  for (const auto& [p, l] : on_) {  // (normalised: roots; sorted by point, then line)
    lines_of_[std::size_t(p)].push_back(l);
    points_of_[std::size_t(l)].push_back(p);
  }
  indexed_ = true;
}

std::vector<int> Incidences::common_points(int line_a, int line_b) const {
  const std::vector<int>&a = points_of_[std::size_t(line_a)], &b = points_of_[std::size_t(line_b)];
  std::vector<int> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// Two lines known distinct share at most one point: their common points are one.
bool Incidences::merge_common_points(int line_a, int line_b) {
  const std::vector<int> common = common_points(line_a, line_b);
  bool changed = false;
  for (std::size_t i = 1; i < common.size(); ++i) changed = union_points(common[0], common[i]) || changed;
  return changed;
}

void Incidences::close_rules() {
  for (bool changed = true; changed;) {
    changed = false;
    // Normalise the incidence pairs to the current roots, and index them.
    std::set<std::pair<int, int>> normal;
    for (const auto& [p, l] : on_) normal.insert({find_point(p), find_line(l)});
    on_ = std::move(normal);
    index();
    const int points = m_ + n_ + 1;
    // Points at the same exact position are one point. (A's vertices are
    // pairwise distinct, the scene being validated: only chain points join.)
    for (int j = 0; j <= n_; ++j) {
      const auto a = position(chain_point(j));
      if (!a) continue;
      if (const std::optional<int> v = catalogue_->a_vertex_at(*a); v && union_points(*v, chain_point(j))) changed = true;
      for (int k = j + 1; k <= n_; ++k) {
        const auto b = position(chain_point(k));
        if (b && a->x == b->x && a->y == b->y && union_points(chain_point(j), chain_point(k))) changed = true;
      }
    }
    if (changed) continue;
    // Two lines through two distinct common points are one line (distinct:
    // different exact positions, the two ends of one link, or known apart).
    std::set<std::pair<int, int>> apart;
    for (int k = 0; k < n_; ++k) apart.insert(std::minmax(find_point(chain_point(k)), find_point(chain_point(k + 1))));
    for (const auto& [u, v] : apart_) apart.insert(std::minmax(find_point(u), find_point(v)));
    auto distinct = [&](int p, int q) {
      if (find_point(p) == find_point(q)) return false;
      auto a = position(p), b = position(q);
      if (a && b) return !(a->x == b->x && a->y == b->y);
      return apart.count(std::minmax(find_point(p), find_point(q))) > 0;
    };
    for (int r = 0; r < points && !changed; ++r) {
      const std::vector<int>& through = lines_of_[std::size_t(r)];
      for (std::size_t a = 0; a < through.size() && !changed; ++a) {
        for (std::size_t b = a + 1; b < through.size() && !changed; ++b) {
          const std::vector<int> common = common_points(through[a], through[b]);
          for (std::size_t i = 0; i < common.size() && !changed; ++i)
            for (std::size_t j = i + 1; j < common.size() && !changed; ++j)
              if (distinct(common[i], common[j]) && union_lines(through[a], through[b])) changed = true;
        }
      }
    }
    if (changed) continue;
    // Two lines known distinct (a point of one is off the other) share at
    // most one point: their common points are one point. The known facts,
    // and the scene's own: A's vertex v is off every edge line it is not
    // exactly on (on_ holds each (v, edge line) that is exact; a line class
    // holding an edge line has an edge line as its root, the smallest index).
    for (const auto& [p, l] : off_) {
      const int P = find_point(p), L = find_line(l);
      for (int k : lines_of_[std::size_t(P)])
        if (k != L && merge_common_points(L, k)) changed = true;
      if (changed) break;
    }
    for (int v = 0; v < m_ && !changed; ++v) {
      for (int k : lines_of_[std::size_t(v)]) {
        for (int r : points_of_[std::size_t(k)]) {
          if (r == v) continue;
          for (int L : lines_of_[std::size_t(r)]) {
            if (L == k || L >= m_ || std::binary_search(points_of_[std::size_t(L)].begin(), points_of_[std::size_t(L)].end(), v)) continue;
            if (merge_common_points(L, k)) changed = true;
          }
          if (changed) break;
        }
        if (changed) break;
      }
    }
    if (changed) continue;
    // A link parallel to an edge's line through a common point lies on it.
    for (const auto& [link_line, edge_line] : parallel_) {
      if (changed || find_line(link_line) == find_line(edge_line)) continue;
      for (int p : points_of_[std::size_t(find_line(link_line))]) {
        if (on_line(p, edge_line) && union_lines(link_line, edge_line)) {
          changed = true;
          break;
        }
      }
    }
    // On a line, a projection at an end's value is that end: A's vertex on
    // a link's line with (a - pk).(p(k+1) - pk) = 0 is pk, = lk^2 is p(k+1)
    // (the link's length known); a chain vertex on an edge's line with
    // (pj - ea).(eb - ea) = 0 is ea, = |e|^2 is eb.
    for (const Fact& f : at_end_) {
      if (changed) break;
      if (f.kind == Fact::Kind::AVertexAtLinkEnd) {
        const bool on = on_line(a_point(f.p), m_ + f.q);
        const bool length_ok = f.end == f.q || length_known_[std::size_t(f.q)];
        if (on && length_ok && union_points(a_point(f.p), chain_point(f.end))) changed = true;
      } else {
        if (on_line(chain_point(f.p), f.q) && union_points(chain_point(f.p), a_point(f.end))) changed = true;
      }
    }
    // A point on two fixed, non-parallel lines is at their intersection; a
    // point with one coordinate known on a fixed line that is not parallel
    // to that coordinate's axis is at the line's point with that coordinate.
    // (A's vertices have their positions: only chain points are asked.)
    for (int j = 0; j <= n_ && !changed; ++j) {
      const int p = chain_point(j);
      if (position(p) || find_point(p) != p) continue;
      std::vector<std::pair<ExactPoint, ExactPoint>> through;
      for (int l : lines_of_[std::size_t(p)])
        if (auto fl = fixed_line(l)) through.push_back(*fl);
      auto& x = x_[std::size_t(p)];
      auto& y = y_[std::size_t(p)];
      for (const auto& [a, b] : through) {
        if (x && a.x != b.x) {  // a + t (b - a) with that x
          y = a.y + (*x - a.x) / (b.x - a.x) * (b.y - a.y);
          changed = true;
          break;
        }
        if (y && a.y != b.y) {
          x = a.x + (*y - a.y) / (b.y - a.y) * (b.x - a.x);
          changed = true;
          break;
        }
      }
      for (std::size_t i = 0; i < through.size() && !changed; ++i) {
        for (std::size_t k = i + 1; k < through.size() && !changed; ++k) {
          const auto &[a, b] = through[i];
          const auto &[c2, d] = through[k];
          const Rational ux = b.x - a.x, uy = b.y - a.y, vx = d.x - c2.x, vy = d.y - c2.y;
          const Rational det = ux * vy - uy * vx;
          if (det == 0) continue;
          // a + t u = c + r v
          const Rational t = ((c2.x - a.x) * vy - (c2.y - a.y) * vx) / det;
          x_[std::size_t(p)] = a.x + t * ux;
          y_[std::size_t(p)] = a.y + t * uy;
          changed = true;
        }
      }
    }
  }
}

const std::vector<std::pair<ExactPoint, ExactPoint>>& Incidences::fixed_lines_through(int p) const {
  if (!tabulated_) throw std::logic_error("Incidences::fixed_lines_through before close()");
  if (p < m_ || p > m_ + n_) throw std::logic_error("Incidences::fixed_lines_through of a point that is no chain vertex");
  return lines_through_[std::size_t(p - m_)];
}

// The lines through p's class (from the index when it is current).
std::vector<int> Incidences::lines_through_class(int p) const {
  const int P = find_point(p);
  if (indexed_) return lines_of_[std::size_t(P)];
  std::vector<int> out;
  for (const auto& [point, line] : on_)
    if (point == P) out.push_back(line);
  return out;
}

std::vector<std::pair<ExactPoint, ExactPoint>> Incidences::fixed_lines_through_uncached(int p) const {
  std::vector<std::pair<ExactPoint, ExactPoint>> out;
  for (int line : lines_through_class(p))
    if (const auto* fl = cached_fixed_line(line)) out.push_back(*fl);
  return out;
}

bool Incidences::coincide(int p, int q) const {
  if (tabulated_) return root_[std::size_t(p)] == root_[std::size_t(q)];
  return coincide_uncached(p, q);
}

bool Incidences::collinear(int p, int q, int r) const {
  if (!tabulated_) return collinear_uncached(p, q, r);
  // Remembered by sorted triple (a closure answers a few of its triples,
  // for every piece of a segment).
  std::array<std::uint64_t, 3> t{std::uint64_t(p), std::uint64_t(q), std::uint64_t(r)};
  std::sort(t.begin(), t.end());
  const std::uint64_t P = std::uint64_t(points_), key = (t[0] * P + t[1]) * P + t[2];
  auto it = collinear_known_.find(key);
  if (it == collinear_known_.end()) it = collinear_known_.emplace(key, collinear_uncached(p, q, r)).first;
  return it->second;
}

bool Incidences::coincide_uncached(int p, int q) const {
  if (find_point(p) == find_point(q)) return true;
  const ExactPoint *a = cached_position(p), *b = cached_position(q);
  return a && b && a->x == b->x && a->y == b->y;
}

bool Incidences::collinear_uncached(int p, int q, int r) const {
  if (coincide(p, q) || coincide(q, r) || coincide(p, r)) return true;
  const int P = find_point(p), Q = find_point(q), R = find_point(r);
  for (int line : lines_through_class(P))
    if (on_line(Q, line) && on_line(R, line)) return true;
  const ExactPoint *a = cached_position(p), *b = cached_position(q), *c = cached_position(r);
  if (a && b && c) return (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x) == 0;
  // Two of them on a fixed line, the third at a known position on it.
  const int pts[3] = {P, Q, R};
  for (int s = 0; s < 3; ++s) {
    const int u = pts[s], v = pts[(s + 1) % 3], w = pts[(s + 2) % 3];
    const ExactPoint* pw = cached_position(w);
    if (!pw) continue;
    for (int line : lines_through_class(u)) {
      if (!on_line(v, line)) continue;
      if (const auto* fl = cached_fixed_line(line)) {
        const auto& [a0, a1] = *fl;
        if ((a1.x - a0.x) * (pw->y - a0.y) - (a1.y - a0.y) * (pw->x - a0.x) == 0) return true;
      }
    }
  }
  return false;
}

bool Incidences::implies(const Fact& f) const {
  switch (f.kind) {
    case Fact::Kind::Length: return false;  // never implied: lengths must be equations
    case Fact::Kind::LinkParallelToEdge: {
      // The link lies on the edge's line.
      const int e = f.q, k = f.p;
      const int ea = a_point(e), eb = a_point(int(scene_->polygon.next(std::size_t(e))));
      return collinear(chain_point(k), ea, eb) && collinear(chain_point(k + 1), ea, eb);
    }
    case Fact::Kind::AVertexAtLinkEnd: return coincide(a_point(f.p), chain_point(f.end));
    case Fact::Kind::ChainAtEdgeEnd: return coincide(chain_point(f.p), a_point(f.end));
    case Fact::Kind::ChainOnEdgeLine: {
      const int e = f.q;
      return collinear(chain_point(f.p), a_point(e), a_point(int(scene_->polygon.next(std::size_t(e)))));
    }
    case Fact::Kind::AVertexOnLink: return collinear(a_point(f.p), chain_point(f.q), chain_point(f.q + 1));
    case Fact::Kind::ChainXAt: {
      const auto& x = x_[std::size_t(find_point(chain_point(f.p)))];
      return x && *x == f.value;
    }
    case Fact::Kind::ChainYAt: {
      const auto& y = y_[std::size_t(find_point(chain_point(f.p)))];
      return y && *y == f.value;
    }
  }
  return false;
}

bool Incidences::fixes_length(int k) const {
  const std::optional<ExactPoint> a = position(chain_point(k)), b = position(chain_point(k + 1));
  if (!a || !b) return false;
  const Rational dx = b->x - a->x, dy = b->y - a->y;
  return dx * dx + dy * dy == scene_->chain.length_squared(std::size_t(k));
}

std::map<int, Rational> Incidences::fixed_coordinates() const {
  std::map<int, Rational> out;
  for (int j = 0; j <= n_; ++j) {
    const int root = find_point(chain_point(j));
    if (x_[std::size_t(root)]) out[2 * j] = *x_[std::size_t(root)];
    if (y_[std::size_t(root)]) out[2 * j + 1] = *y_[std::size_t(root)];
  }
  return out;
}

}  // namespace csgen::proofs
