#pragma once
// The polynomial constraint system of a contact formation (DESIGN.md §5).
//
// The CF's incidences are first analysed into an IncidenceStructure: chain
// vertices pinned to A's vertices (v-v), lines through two of A's vertices
// with the chain vertices that lie on them (e-v, e-e, and v-e when the link's
// line is such a line), and link lines through one A vertex (v-e). The
// equations are generated from that structure, which drops redundant
// incidences exactly (a joint wrapped around a corner by two e-e contacts
// already sits on the corner; a vertex on a link that already lies along that
// vertex's edge line). The same structure tells the box sign source which
// predicates the equations force to zero.

#include <cstdint>
#include <cstddef>
#include <string>
#include <vector>

#include "csgen/kernel/exact_signs.h"
#include "csgen/motion/polynomial.h"
#include "csgen/topology/contact_formation.h"

namespace csgen {

class IncidenceStructure {
 public:
  IncidenceStructure(const Scene& scene, const ContactFormation& cf);

  struct Line {
    std::size_t a0, a1;                // two of A's vertices defining the line
    std::vector<std::size_t> a_on;     // every A vertex exactly on the line
    std::vector<std::size_t> b_on;     // chain vertices on it (by the equations)
    std::vector<std::string> sources;  // PCs that put them there
  };
  struct LinkLine {
    std::size_t link;
    std::size_t a_vertex;  // A's vertex on the link's line
  };

  // A's vertex a chain vertex is pinned to by a v-v PC, or -1.
  int pinned_to(std::size_t j) const { return pinned_[j]; }
  // A's vertex the equations put a chain vertex at: its v-v pin, or the
  // intersection of two lines it lies on when that is a vertex of A
  // (a joint on two edge lines sits at their common corner), or -1.
  int located_at(std::size_t j) const { return pinned_[j] >= 0 ? pinned_[j] : derived_[j]; }
  const std::vector<Line>& lines() const { return lines_; }
  const std::vector<LinkLine>& link_lines() const { return link_lines_; }
  // Notes on incidences dropped as implied by others ("v1-v1 implies e0-v1's line equation").
  const std::vector<std::string>& redundant() const { return redundant_; }
  // Contradictions found exactly (e.g. a chain vertex pinned to two A vertices).
  const std::vector<std::string>& contradictions() const { return contradictions_; }

  // The equations force these to vanish at every solution.
  // (Inline: every predicate of every classification asks them first.)
  bool forces_coincident(PointRef p, PointRef q) const { return canonical(p) == canonical(q); }
  bool forces_collinear(PointRef p, PointRef q, PointRef r) const {
    if (collinear_.empty()) return collinear_from_lines(p, q, r);
    const std::size_t bit = (point_id(p) * points_ + point_id(q)) * points_ + point_id(r);
    return (collinear_[bit >> 6] >> (bit & 63)) & 1;
  }
  // x (a chain vertex) lies, by the equations, on a line through exactly one
  // of A's vertices a and b: then x is in the open segment (a, b) only if it
  // is the lines' common point, that vertex, which the open segment excludes.
  bool forces_outside_open_segment(PointRef x, PointRef a, PointRef b) const;

 private:
  PointRef canonical(PointRef p) const {
    if (p.body == PointRef::Body::B) {
      const int at = located_at(static_cast<std::size_t>(p.index));
      if (at >= 0) return PointRef::a(static_cast<std::size_t>(at));
    }
    return p;
  }
  bool on_line(const Line& l, PointRef p) const;
  bool collinear_from_lines(PointRef p, PointRef q, PointRef r) const;
  std::size_t point_id(PointRef p) const {
    return p.body == PointRef::Body::A ? static_cast<std::size_t>(p.index) : a_count_ + static_cast<std::size_t>(p.index);
  }
  std::size_t a_count_ = 0, points_ = 0;
  // forces_collinear for every ordered triple of point ids, one bit each (a
  // lookup table: a search keeps one structure per hypothesized CF).
  std::vector<std::uint64_t> collinear_;
  void set_collinear(std::size_t x, std::size_t y, std::size_t z) {
    const std::size_t bit = (x * points_ + y) * points_ + z;
    collinear_[bit >> 6] |= std::uint64_t(1) << (bit & 63);
  }
  std::size_t line_through(const Polygon& polygon, std::size_t a, std::size_t b);  // finds or adds

  std::vector<int> pinned_;
  std::vector<int> derived_;
  std::vector<Line> lines_;
  std::vector<LinkLine> link_lines_;
  std::vector<std::string> redundant_;
  std::vector<std::string> contradictions_;
};

struct Equation {
  QuadraticPolynomial poly;
  std::string label;  // "length e0", "v1-v1 x", "e0-v2: on line v0v1", "v0-e0: v0 on link e0"
};

// F(q) = 0 for the configurations with the CF's incidences: n link lengths
// (minus those fixed by two pins) and the normalised incidence equations.
class ConstraintSystem {
 public:
  ConstraintSystem(const Scene& scene, const ContactFormation& cf);

  const ContactFormation& cf() const { return cf_; }
  const IncidenceStructure& incidences() const { return incidences_; }
  std::size_t variable_count() const { return variables_; }
  const std::vector<Equation>& equations() const { return equations_; }
  // (n + 2) - rank of the incidence equations = variables - equations.
  // Negative when the CF is over-determined.
  int dimension() const { return static_cast<int>(variables_) - static_cast<int>(equations_.size()); }

 private:
  ContactFormation cf_;
  IncidenceStructure incidences_;
  std::size_t variables_;
  std::vector<Equation> equations_;
};

// A slice equation fixing one remaining degree of freedom: rational and
// linear in the coordinates, or fixing joint vj's half-angle tangent to t
// (cross(u, w) - t (l(j-1) l(j) + u.w) = 0, u, w the links at vj).
struct Slice {
  enum class Kind { Linear, JointHalfTangent };
  Kind kind = Kind::Linear;
  QuadraticPolynomial poly;
  std::string label;
  int variable = -1;  // coordinate slices (Linear with one variable)
  int joint = -1;     // JointHalfTangent
  Rational value;   // the slice's constant (Linear) or tangent (JointHalfTangent)
};

Slice coordinate_slice(int variable, const Rational& value);
Slice linear_slice(const std::vector<std::pair<int, Rational>>& coefficients, const Rational& value);
Slice joint_half_tangent_slice(const Chain& chain, std::size_t joint, const Rational& t);

// The square system [F; S] in a fixed order: equations, then slices.
struct SquareSystem {
  std::vector<QuadraticPolynomial> rows;
  std::size_t size() const { return rows.size(); }
};
SquareSystem make_square(const ConstraintSystem& system, const std::vector<Slice>& slices);

}  // namespace csgen
