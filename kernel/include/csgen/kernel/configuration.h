#pragma once
// A configuration of chain B: exact rational vertex positions p0..pn with
// |p(k+1) - pk| = lk exactly.
//
// Rotations stay exact through rational half-angle tangents: t = tan(a/2)
// gives cos a = (1 - t^2)/(1 + t^2), sin a = 2t/(1 + t^2), both rational.

#include <array>
#include <string>
#include <vector>

#include "csgen/kernel/scene.h"

namespace csgen {

class Configuration {
 public:
  // Throws std::invalid_argument naming the first link whose length is wrong,
  // or a vertex count that does not match the chain.
  static Configuration from_vertices(const Chain& chain, std::vector<ExactPoint> vertices);

  // Base vertex p0, base orientation tan(phi/2) and per joint tan(theta_j/2)
  // (theta_j: signed turn from link j-1 to link j, counter-clockwise positive).
  static Configuration from_pose(const Chain& chain, const ExactPoint& base, const Rational& base_half_tangent,
                                 const std::vector<Rational>& joint_half_tangents);

  std::size_t vertex_count() const { return vertices_.size(); }
  const ExactPoint& vertex(std::size_t j) const { return vertices_[j]; }
  const std::vector<ExactPoint>& vertices() const { return vertices_; }

  // Floating-point view, for drawing and for numeric guesses only.
  std::vector<std::array<double, 2>> to_float() const;

 private:
  explicit Configuration(std::vector<ExactPoint> v) : vertices_(std::move(v)) {}
  std::vector<ExactPoint> vertices_;
};

// The exact unit vector (cos a, sin a) of the angle a with tan(a/2) = t.
ExactPoint unit_from_half_tangent(const Rational& t);

// Parses "x0,y0 x1,y1 ..." (exact decimals or fractions); throws
// std::invalid_argument with a message naming the bad item.
std::vector<ExactPoint> parse_vertex_list(const std::string& text);

// Formats vertices as "x0,y0 x1,y1 ..." with exact numbers.
std::string format_vertex_list(const std::vector<ExactPoint>& vertices);

}  // namespace csgen
