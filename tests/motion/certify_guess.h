#pragma once
// Shared by the motion tests: certify options that snap the guess
// "x0,y0 x1,y1 ..." onto the CF (an exact configuration first, or a box).

#include <array>
#include <string>
#include <vector>

#include "csgen/kernel/configuration.h"
#include "csgen/motion/state_certificate.h"

namespace csgen::testing {

inline CertifyOptions guess_at(const std::string& vertices, bool prefer_exact = true) {
  CertifyOptions o;
  std::vector<std::array<double, 2>> g;
  for (const auto& p : parse_vertex_list(vertices)) g.push_back({to_double(p.x), to_double(p.y)});
  o.guess = g;
  o.prefer_exact = prefer_exact;
  return o;
}

}  // namespace csgen::testing
