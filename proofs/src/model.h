#pragma once
// The checker's own model of contacts: principal contacts and their
// equations (rebuilt from the scene, never read from a certificate), and the
// incidences those equations force (which points coincide, which lie on a
// common line), closed under the few plane-geometry implications the
// generator's normalisation relies on.

#include <cstdint>
#include <deque>
#include <map>
#include <tuple>
#include <unordered_map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "csgen/kernel/scene.h"
#include "poly.h"

namespace csgen::proofs {

// A's element first: kind_a/kind_b 'v' or 'e', then indices.
struct Pc {
  char kind_a = 'v', kind_b = 'v';
  int a = 0, b = 0;
  auto operator<=>(const Pc&) const = default;
  bool ee() const { return kind_a == 'e' && kind_b == 'e'; }
};
std::string to_string(const Pc& pc);
std::string to_string(const std::set<Pc>& cf);
// "v2-e1" for the scene (indices in range); nullopt when malformed.
std::optional<Pc> parse_pc(const std::string& text, const Scene& scene);

// One equation's meaning.
struct Fact {
  enum class Kind {
    Length,           // |p(k+1) - pk| = lk                          (p = k)
    ChainOnEdgeLine,  // cross(eb - ea, pj - ea) = 0                 (p = j, q = e)
    AVertexOnLink,    // cross(p(k+1) - pk, a - pk) = 0              (p = a, q = k)
    ChainXAt,         // xj = value                                  (p = j)
    ChainYAt,         // yj = value                                  (p = j)
    LinkParallelToEdge,  // cross(eb - ea, p(k+1) - pk) = 0          (p = k, q = e)
    AVertexAtLinkEnd,    // (a - pk).(p(k+1) - pk) = 0 or lk^2       (p = a, q = k, end = k or k+1)
    ChainAtEdgeEnd,      // (pj - ea).(eb - ea) = 0 or |e|^2         (p = j, q = e, end = ea or eb)
  };
  Kind kind;
  int p = 0, q = 0;
  int end = 0;       // AVertexAtLinkEnd: chain vertex k or k+1; ChainAtEdgeEnd: A vertex ea or eb
  Rational value;    // ChainX/YAt
  Poly poly;         // the equation, as the checker writes it
};

// |p(k+1) - p(k)|^2 - l_k^2, link k's length equation as the checker writes it.
Poly link_length_equation(const Scene& scene, int k);

// Every equation of a scene the checker can recognise.
class Catalogue {
 public:
  explicit Catalogue(const Scene& scene);
  std::vector<Fact> of_pc(const Pc& pc) const;  // the PC's incidence equations
  std::vector<Fact> lengths() const;
  // The facts whose polynomials are proportional to f (several when edges
  // are parallel or on one line; pins are recognised for any value).
  std::vector<Fact> recognise(const Poly& f) const;
  // (A's vertex, edge) pairs with the vertex exactly on the edge's line but
  // not one of its ends (two edges of a notch's rim on one line): facts of
  // the scene, found once (exact, behind an interval filter).
  const std::vector<std::pair<int, int>>& a_vertices_on_edge_lines() const { return a_on_lines_; }
  // The vertex of A at exactly this position, if any (A's vertices are
  // pairwise distinct: the scene is validated).
  std::optional<int> a_vertex_at(const ExactPoint& p) const;

 private:
  const Scene* scene_;
  std::vector<Fact> all_;  // lengths, chain-on-edge-line, A-vertex-on-link
  std::vector<std::pair<int, int>> a_on_lines_;
  // Lookups that keep the checker linear in A's size: the facts by their
  // polynomial scaled to a leading coefficient 1 (proportional polynomials
  // share it), by (kind, p, q), and A's vertices by position.
  std::map<std::string, std::vector<std::size_t>> by_monic_;
  std::map<std::tuple<int, int, int>, std::size_t> by_kind_;
  std::map<std::pair<Rational, Rational>, int> a_by_position_;
};

// Points: A's vertices 0..m-1, then chain vertices m..m+n. Lines: A's edge
// lines 0..m-1, then link lines m..m+n-1.
class Incidences {
 public:
  // Starts from the scene's own incidences: each chain vertex on its links'
  // lines, each A vertex on its edges' lines and on every other edge line it
  // lies on exactly (the catalogue's a_vertices_on_edge_lines).
  Incidences(const Scene& scene, const Catalogue& catalogue);
  void add(const Fact& f);
  // Points p and q (point indices below) are distinct: a strict inequality
  // certified over a box known to hold the configuration, not an equation.
  // It lets two lines through p and q be one line.
  void add_apart(int p, int q);
  // Point p is not on line l (same kind of fact): two lines, one with a
  // point off the other, are distinct and share at most one point.
  void add_off_line(int p, int l);
  void close();  // apply the implications until nothing changes; then tabulates the queries

  int a_point(int v) const { return v; }
  int chain_point(int j) const { return m_ + j; }
  bool coincide(int p, int q) const;
  bool collinear(int p, int q, int r) const;
  // The point's exact position when the facts fix it.
  std::optional<ExactPoint> position(int p) const;
  bool implies(const Fact& f) const;
  // Link k's length holds because the facts put both its ends at exact
  // positions that far apart (a link spanning two pinned vertices).
  bool fixes_length(int k) const;
  // The fixed lines (each given by two distinct exact points) the point is
  // known to lie on. After close() only (a reference into its table).
  // (Chain points only: the classification asks for nothing else.)
  const std::vector<std::pair<ExactPoint, ExactPoint>>& fixed_lines_through(int p) const;
  // Chain coordinates fixed by the facts (variable -> value).
  std::map<int, Rational> fixed_coordinates() const;

 private:
  void close_rules();
  const ExactPoint* cached_position(int p) const;
  const std::pair<ExactPoint, ExactPoint>* cached_fixed_line(int l) const;
  bool coincide_uncached(int p, int q) const;
  std::vector<std::pair<ExactPoint, ExactPoint>> fixed_lines_through_uncached(int p) const;
  bool collinear_uncached(int p, int q, int r) const;
  int find_point(int p) const;
  int find_line(int l) const;
  bool union_points(int p, int q);
  bool union_lines(int l, int k);
  bool on_line(int point_class, int line_class) const;
  // The incidences by class, from on_ (sorted lists): lines through each
  // point root, points on each line root. Rebuilt on each round of the
  // closure and once it is done; the rules and queries walk these instead
  // of all of on_, so a closure costs time linear in A's size.
  void index();
  std::vector<int> lines_through_class(int p) const;
  std::vector<int> common_points(int line_a, int line_b) const;
  bool merge_common_points(int line_a, int line_b);
  std::optional<std::pair<ExactPoint, ExactPoint>> fixed_line(int line_class) const;  // two distinct points

  const Scene* scene_;
  const Catalogue* catalogue_;
  int m_, n_;
  mutable std::vector<int> point_parent_, line_parent_;
  std::vector<std::optional<Rational>> x_, y_;  // per point class root (chain points)
  std::set<std::pair<int, int>> on_;            // (point root, line root), kept normalised by close()
  std::vector<bool> length_known_;              // per link: its length equation holds
  std::set<std::pair<int, int>> parallel_;      // (link line, edge line) indices, as added
  std::vector<Fact> at_end_;                    // AVertexAtLinkEnd / ChainAtEdgeEnd facts
  std::vector<std::pair<int, int>> apart_;      // point pairs known distinct (add_apart)
  std::vector<std::pair<int, int>> off_;        // (point, line) known apart (add_off_line)
  // The queries, tabulated by close() (the classification asks them for
  // every predicate of every piece).
  bool tabulated_ = false, caches_ready_ = false;
  std::vector<std::optional<ExactPoint>> pos_cache_;                         // by point root
  std::vector<std::optional<std::pair<ExactPoint, ExactPoint>>> line_cache_;  // by line index
  mutable std::deque<std::optional<ExactPoint>> scratch_positions_;          // (before tabulation)
  mutable std::deque<std::optional<std::pair<ExactPoint, ExactPoint>>> scratch_lines_;
  bool indexed_ = false;
  std::vector<std::vector<int>> lines_of_, points_of_;
  int points_ = 0;
  std::vector<int> root_;  // each point's class root (coincide: same root)
  // collinear() answers by sorted triple, filled when asked (an Incidences
  // is used by one thread; a full table would be cubic in A's size).
  mutable std::unordered_map<std::uint64_t, bool> collinear_known_;
  std::vector<std::vector<std::pair<ExactPoint, ExactPoint>>> lines_through_;  // by chain vertex
};

}  // namespace csgen::proofs
