#pragma once
// The immutable scene model: polygon A, chain B, seeds (DESIGN.md §3).
//
// A keeps the user's numbering and orientation: vertex vi, edge ei from vi to
// v(i+1 mod m). B has n links e0..e(n-1) and vertices v0..vn; link ek joins vk
// and v(k+1); the joints are v1..v(n-1). Everything is exact.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "csgen/kernel/point.h"
#include "csgen/kernel/rational.h"

namespace csgen {

using ExactPoint = Point2<Rational>;

class Polygon {
 public:
  // Validates (throws InputError naming `file` and `place`): at least 3
  // vertices, no repeated vertex, no three consecutive collinear vertices, no
  // self-intersection.
  Polygon(std::vector<ExactPoint> vertices, const std::string& file = {}, const std::string& place = "polygon");

  std::size_t size() const { return vertices_.size(); }
  const ExactPoint& vertex(std::size_t i) const { return vertices_[i % vertices_.size()]; }
  const std::vector<ExactPoint>& vertices() const { return vertices_; }
  // +1 when the user's numbering runs counter-clockwise, -1 when clockwise.
  int orientation() const { return orientation_; }
  // Interior angle below 180 degrees.
  bool vertex_convex(std::size_t i) const { return convex_[i % convex_.size()]; }
  bool is_convex() const { return all_convex_; }
  std::size_t next(std::size_t i) const { return (i + 1) % size(); }
  std::size_t prev(std::size_t i) const { return (i + size() - 1) % size(); }
  Rational edge_length_squared(std::size_t i) const;
  // Tight double enclosures of the vertices: {x_lo, x_hi, y_lo, y_hi}.
  const std::array<double, 4>& vertex_bounds(std::size_t i) const { return bounds_[i % bounds_.size()]; }

 private:
  std::vector<ExactPoint> vertices_;
  std::vector<std::array<double, 4>> bounds_;
  int orientation_ = 0;
  std::vector<bool> convex_;
  bool all_convex_ = false;
};

struct JointLimit {
  Rational lo_deg;
  Rational hi_deg;
};

class Chain {
 public:
  // Validates lengths (positive) and limits (n-1 pairs inside (-180, 180), lo < hi).
  Chain(std::vector<Rational> lengths, std::vector<JointLimit> limits = {}, const std::string& file = {},
        const std::string& place = "chain");

  std::size_t links() const { return lengths_.size(); }
  std::size_t vertex_count() const { return lengths_.size() + 1; }
  const Rational& length(std::size_t k) const { return lengths_[k]; }
  const Rational& length_squared(std::size_t k) const { return lengths_squared_[k]; }
  const std::vector<Rational>& lengths() const { return lengths_; }
  // Empty when the scene gives no limits: then only folding (theta = +-180) is excluded.
  const std::vector<JointLimit>& joint_limits() const { return limits_; }
  bool has_joint_limits() const { return !limits_.empty(); }
  // Limit of joint vj (1 <= j <= n-1).
  const JointLimit& joint_limit(std::size_t j) const { return limits_[j - 1]; }
  // Doubles [lo, hi] enclosing tan(L / 2) when `degrees` is one of joint
  // vj's limits L, certified (MPFI); nullptr for any other angle: the
  // double-interval filter of the joint-limit predicates
  // (compare_turn_half_tangent, kernel/interval.h).
  const std::array<double, 2>* limit_half_tangent(std::size_t j, const Rational& degrees) const {
    if (limits_.empty()) return nullptr;
    const JointLimit& lim = limits_[j - 1];
    if (degrees == lim.lo_deg) return &limit_half_tangents_[2 * (j - 1)];
    if (degrees == lim.hi_deg) return &limit_half_tangents_[2 * (j - 1) + 1];
    return nullptr;
  }

 private:
  std::vector<Rational> lengths_;
  std::vector<Rational> lengths_squared_;
  std::vector<JointLimit> limits_;
  std::vector<std::array<double, 2>> limit_half_tangents_;
};

// A seed as written in the scene file; its PCs are parsed by topology/, which
// knows PC notation (the kernel only keeps the text and where it came from).
struct SeedSpec {
  std::vector<std::string> pcs;
  std::string place;  // e.g. "seeds[0]"
  std::optional<std::vector<std::array<double, 2>>> guess;
};

struct Scene {
  std::string name;
  std::string description;
  std::string units;
  std::string source;  // file name, or "<built-in>"
  Polygon polygon;
  Chain chain;
  std::vector<SeedSpec> seeds;
};

}  // namespace csgen
