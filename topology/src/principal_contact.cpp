#include "csgen/topology/principal_contact.h"

#include <cctype>

#include "csgen/kernel/input_error.h"

namespace csgen {

std::string to_string(const Element& e) {
  std::string s(1, e.is_vertex() ? 'v' : 'e');
  s += std::to_string(e.index);
  return s;
}

std::string to_string(const PrincipalContact& pc) { return to_string(pc.a) + "-" + to_string(pc.b); }

namespace {

bool parse_element(std::string_view t, Element* out) {
  if (t.size() < 2 || (t[0] != 'v' && t[0] != 'e') || t.size() > 8) return false;
  int index = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(t[i]))) return false;
    index = index * 10 + (t[i] - '0');
  }
  if (t.size() > 2 && t[1] == '0') return false;  // no leading zeros: "v01"
  *out = t[0] == 'v' ? Element::vertex(index) : Element::edge(index);
  return true;
}

std::string range_text(char letter, std::size_t count) {
  std::string s;
  s += letter;
  s += "0";
  if (count > 1) {
    s += "..";
    s += letter;
    s += std::to_string(count - 1);
  }
  return s;
}

}  // namespace

PrincipalContact parse_principal_contact(std::string_view text, const Scene& scene, const std::string& file,
                                         const std::string& place) {
  const std::string quoted = "\"" + std::string(text.substr(0, 40)) + "\"";
  auto dash = text.find('-');
  Element a{}, b{};
  if (dash == std::string_view::npos || !parse_element(text.substr(0, dash), &a) ||
      !parse_element(text.substr(dash + 1), &b)) {
    throw InputError(file, place,
                     "bad principal contact " + quoted +
                         ": expected <A element>-<B element> such as v2-e1, e0-v3, v1-v0 or e2-e0");
  }
  const std::size_t m = scene.polygon.size(), n = scene.chain.links();
  if (a.is_vertex() && static_cast<std::size_t>(a.index) >= m) {
    throw InputError(file, place, "PC " + quoted + ": polygon A has no vertex v" + std::to_string(a.index) +
                                      " (it has " + range_text('v', m) + ")");
  }
  if (a.is_edge() && static_cast<std::size_t>(a.index) >= m) {
    throw InputError(file, place, "PC " + quoted + ": polygon A has no edge e" + std::to_string(a.index) +
                                      " (it has " + range_text('e', m) + ")");
  }
  if (b.is_vertex() && static_cast<std::size_t>(b.index) > n) {
    throw InputError(file, place, "PC " + quoted + ": chain B has no vertex v" + std::to_string(b.index) +
                                      " (it has " + range_text('v', n + 1) + ")");
  }
  if (b.is_edge() && static_cast<std::size_t>(b.index) >= n) {
    throw InputError(file, place, "PC " + quoted + ": chain B has no link e" + std::to_string(b.index) +
                                      " (it has " + range_text('e', n) + ")");
  }
  return {a, b};
}

bool polygon_elements_adjacent(const Polygon& polygon, const Element& x, const Element& y) {
  if (x.kind == y.kind) return false;
  const Element& v = x.is_vertex() ? x : y;
  const Element& e = x.is_vertex() ? y : x;
  // Edge ei is bounded by vi and v(i+1 mod m).
  return static_cast<std::size_t>(v.index) == static_cast<std::size_t>(e.index) ||
         static_cast<std::size_t>(v.index) == polygon.next(static_cast<std::size_t>(e.index));
}

bool chain_elements_adjacent(const Element& x, const Element& y) {
  if (x.kind == y.kind) return false;
  const Element& v = x.is_vertex() ? x : y;
  const Element& e = x.is_vertex() ? y : x;
  // Link ek is bounded by vk and v(k+1).
  return v.index == e.index || v.index == e.index + 1;
}

}  // namespace csgen
