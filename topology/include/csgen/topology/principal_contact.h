#pragma once
// Boundary elements and principal contacts in the paper's notation
// (DESIGN.md §4): A's element first, then B's, e.g. "v2-e1" is vertex 2 of A
// on link 1 of B; "e0-v3", "v1-v0", "e2-e0".

#include <compare>
#include <string>
#include <string_view>

#include "csgen/kernel/scene.h"

namespace csgen {

// Edge sorts before Vertex so that CFs print in the paper's order
// ({e1-e0, e1-e1, v1-v2}: by kind letter, then by index).
enum class ElementKind : unsigned char { Edge = 0, Vertex = 1 };

struct Element {
  ElementKind kind;
  int index;
  static Element vertex(int i) { return {ElementKind::Vertex, i}; }
  static Element edge(int i) { return {ElementKind::Edge, i}; }
  bool is_vertex() const { return kind == ElementKind::Vertex; }
  bool is_edge() const { return kind == ElementKind::Edge; }
  friend auto operator<=>(const Element&, const Element&) = default;
};

std::string to_string(const Element& e);  // "v3", "e1"

// The A-element / B-element pair of a contact.
struct PrincipalContact {
  Element a;  // element of polygon A
  Element b;  // element of chain B
  friend auto operator<=>(const PrincipalContact&, const PrincipalContact&) = default;

  enum class Type { VV, VE, EV, EE };
  Type type() const {
    if (a.is_vertex()) return b.is_vertex() ? Type::VV : Type::VE;
    return b.is_vertex() ? Type::EV : Type::EE;
  }
  bool is_point_contact() const { return type() != Type::EE; }
};

std::string to_string(const PrincipalContact& pc);  // "v2-e1"

// Parses "v2-e1" and checks that both elements exist in the scene; throws
// InputError naming `file` and `place` (e.g. "v7" on a triangle).
PrincipalContact parse_principal_contact(std::string_view text, const Scene& scene, const std::string& file,
                                         const std::string& place);

// A and B adjacency: a vertex and an edge it bounds are adjacent.
bool polygon_elements_adjacent(const Polygon& polygon, const Element& x, const Element& y);
bool chain_elements_adjacent(const Element& x, const Element& y);

}  // namespace csgen
