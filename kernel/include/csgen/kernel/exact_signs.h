#pragma once
// The exact sign source: primitive predicates on one rational configuration,
// filtered through one mechanism (double intervals first, exact rationals only
// when the interval cannot decide), with per-stage counters.
//
// A *sign source* is the small traits class every composite predicate and the
// topology classification are written over (contact_predicates.h). It answers
// sign queries on named points: A's vertices and B's vertices. Two sources
// exist: ExactSigns (here; never uncertain) and the box source of motion/
// (certified over an interval box, or Uncertain).

#include <cstddef>
#include <vector>

#include "csgen/kernel/configuration.h"
#include "csgen/kernel/mpfi_interval.h"
#include "csgen/kernel/scene.h"
#include "csgen/kernel/sign.h"

namespace csgen {

// A named point: vertex `index` of polygon A or of chain B.
struct PointRef {
  enum class Body : unsigned char { A, B };
  Body body;
  int index;
  static PointRef a(std::size_t i) { return {Body::A, static_cast<int>(i)}; }
  static PointRef b(std::size_t j) { return {Body::B, static_cast<int>(j)}; }
  friend bool operator==(PointRef p, PointRef q) { return p.body == q.body && p.index == q.index; }
};

class ExactSigns {
 public:
  ExactSigns(const Polygon& polygon, const Chain& chain, const Configuration& configuration);
  // Signs on arbitrary chain points (no link-length check): for predicate
  // tests and for classifying points that are not a configuration. The
  // points must outlive the source.
  ExactSigns(const Polygon& polygon, const Chain& chain, const std::vector<ExactPoint>& chain_points);

  const Polygon& polygon() const { return *polygon_; }
  const Chain& chain() const { return *chain_; }

  // sign of cross(q - p, r - p)
  Sign orientation(PointRef p, PointRef q, PointRef r) const;
  // sign of (q - apex) . (r - apex)
  Sign dot(PointRef apex, PointRef q, PointRef r) const;
  // sign of cross(d, a - p), d = (dx, dy)
  Sign ray_side(PointRef p, int dx, int dy, PointRef a) const;
  // p and q are the same point
  Tri coincide(PointRef p, PointRef q) const;
  // Exact signs decide every segment test themselves.
  bool excludes_open_segment(PointRef, PointRef, PointRef) const { return false; }
  bool separates(std::size_t, PointRef, PointRef) const { return false; }
  bool apart(PointRef, PointRef, PointRef, PointRef) const { return false; }
  bool apart_from_polygon(PointRef, PointRef) const { return false; }
  // sign of (theta_j - degrees), theta_j in (-180, 180] the turn at joint vj
  Sign joint_turn_minus(std::size_t joint, const Rational& degrees) const;

 private:
  struct Cached {
    const ExactPoint* exact;
    double xlo, xhi, ylo, yhi;  // tight double enclosure of the exact point
  };
  const Cached& at(PointRef p) const {
    return p.body == PointRef::Body::A ? a_[static_cast<std::size_t>(p.index)] : b_[static_cast<std::size_t>(p.index)];
  }

  const Polygon* polygon_;
  const Chain* chain_;
  std::vector<Cached> a_, b_;
};

// sign(atan2(s, c) - degrees * pi / 180) for enclosures c, s; Uncertain when
// the enclosures cannot separate the two angles.
Sign compare_atan2_degrees(const MpfiInterval& s, const MpfiInterval& c, const Rational& degrees);

// The same for exact c, s: exact where the limit's sine and cosine are
// rational (0, +-90, 180 degrees), otherwise MPFI at rising precision (a
// rational turn never equals another rational number of degrees, so this
// terminates in practice; Uncertain only beyond 8192 bits).
Sign compare_turn_degrees_exact(const Rational& c, const Rational& s, const Rational& degrees);

}  // namespace csgen
