#include "csgen/kernel/configuration.h"

#include <sstream>
#include <stdexcept>

namespace csgen {

ExactPoint unit_from_half_tangent(const Rational& t) {
  Rational t2 = t * t;
  Rational den = 1 + t2;
  return {(1 - t2) / den, 2 * t / den};
}

Configuration Configuration::from_vertices(const Chain& chain, std::vector<ExactPoint> vertices) {
  if (vertices.size() != chain.vertex_count()) {
    throw std::invalid_argument("expected " + std::to_string(chain.vertex_count()) + " chain vertices v0..v" +
                                std::to_string(chain.links()) + ", got " + std::to_string(vertices.size()));
  }
  for (std::size_t k = 0; k < chain.links(); ++k) {
    Rational d2 = squared_distance(vertices[k], vertices[k + 1]);
    if (d2 != chain.length_squared(k)) {
      throw std::invalid_argument("link e" + std::to_string(k) + " from v" + std::to_string(k) + " to v" +
                                  std::to_string(k + 1) + " has squared length " + to_exact_string(d2) + " (about " +
                                  to_decimal_string(d2, 6) + "), but the scene's length " +
                                  to_exact_string(chain.length(k)) + " squared is " +
                                  to_exact_string(chain.length_squared(k)));
    }
  }
  return Configuration(std::move(vertices));
}

Configuration Configuration::from_pose(const Chain& chain, const ExactPoint& base, const Rational& base_half_tangent,
                                       const std::vector<Rational>& joint_half_tangents) {
  if (joint_half_tangents.size() + 1 != chain.links()) {
    throw std::invalid_argument("expected " + std::to_string(chain.links() - 1) + " joint half-angle tangents, got " +
                                std::to_string(joint_half_tangents.size()));
  }
  std::vector<ExactPoint> v{base};
  ExactPoint dir = unit_from_half_tangent(base_half_tangent);
  for (std::size_t k = 0; k < chain.links(); ++k) {
    if (k > 0) {
      ExactPoint turn = unit_from_half_tangent(joint_half_tangents[k - 1]);
      dir = {dir.x * turn.x - dir.y * turn.y, dir.x * turn.y + dir.y * turn.x};
    }
    const ExactPoint& p = v.back();
    v.push_back({p.x + chain.length(k) * dir.x, p.y + chain.length(k) * dir.y});
  }
  return Configuration(std::move(v));
}

std::vector<std::array<double, 2>> Configuration::to_float() const {
  std::vector<std::array<double, 2>> out;
  for (const auto& p : vertices_) out.push_back({to_double(p.x), to_double(p.y)});
  return out;
}

std::vector<ExactPoint> parse_vertex_list(const std::string& text) {
  std::vector<ExactPoint> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    auto comma = item.find(',');
    if (comma == std::string::npos || item.find(',', comma + 1) != std::string::npos) {
      throw std::invalid_argument("vertex " + std::to_string(out.size()) + " \"" + item + "\" is not of the form x,y");
    }
    ParsedNumber x = parse_exact_number(item.substr(0, comma));
    ParsedNumber y = parse_exact_number(item.substr(comma + 1));
    if (!x.value) throw std::invalid_argument("vertex " + std::to_string(out.size()) + " x: " + x.error);
    if (!y.value) throw std::invalid_argument("vertex " + std::to_string(out.size()) + " y: " + y.error);
    out.push_back({*x.value, *y.value});
  }
  if (out.empty()) throw std::invalid_argument("no vertices given (expected \"x0,y0 x1,y1 ...\")");
  return out;
}

std::string format_vertex_list(const std::vector<ExactPoint>& vertices) {
  std::string s;
  for (const auto& p : vertices) {
    if (!s.empty()) s += ' ';
    s += to_exact_string(p.x) + "," + to_exact_string(p.y);
  }
  return s;
}

}  // namespace csgen
