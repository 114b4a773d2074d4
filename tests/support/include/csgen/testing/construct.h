#pragma once
// Configurations built by construction, for property tests: chain vertices
// placed exactly on A's vertices and edges (rational parameters, rational
// rotations), links run along edges, straight on past corners, or off in
// rational directions. The recipe is a list of small integers so that
// RapidCheck can shrink a failing case to a short, readable one.

#include <optional>
#include <string>
#include <vector>

#include "csgen/kernel/configuration.h"
#include "csgen/kernel/scene.h"

namespace csgen::testing {

// A family of polygons with rational edge lengths, so every unit edge
// direction is rational (convex and non-convex, axis-aligned and slanted).
int base_polygon_count();
std::vector<ExactPoint> base_polygon(int which);

struct RigidMotion {
  Rational half_tangent;  // rotation by the angle whose half-tangent this is
  ExactPoint shift;
};
ExactPoint apply(const RigidMotion& g, const ExactPoint& p);
std::vector<ExactPoint> apply(const RigidMotion& g, const std::vector<ExactPoint>& pts);

// A rational unit direction from a small table (index taken modulo its size).
ExactPoint table_direction(int index);

struct Constructed {
  Scene scene;
  std::vector<ExactPoint> vertices;  // chain vertices p0..pn, exact
  std::string recipe;                // how it was built, for failure messages
};

// Deterministic: the same recipe always builds the same case.
Constructed build_from_recipe(const std::vector<int>& recipe);

// A configuration of a given scene's chain (its link lengths), exact and
// built to touch A: one anchor (a chain vertex at a vertex of A or on an
// edge, a vertex of A on a link, a link along an edge) with its place along
// the element either chosen or solved so that a second contact also holds
// (a chain vertex on an edge's line, or a vertex of A on a link's line:
// linear in that place, so still rational); link directions from a table of
// rational unit vectors. nullopt when the recipe asks for something this
// scene cannot give (an edge of irrational length, a parallel second
// contact). Whether the result is free, and its CF, is for the caller to
// classify.
std::optional<std::vector<ExactPoint>> construct_on(const Scene& scene, const std::vector<int>& recipe,
                                                    std::string* how = nullptr);

// A scene from polygon vertices and link lengths (no seeds).
Scene make_scene(const std::vector<ExactPoint>& polygon, const std::vector<Rational>& links,
                 std::vector<JointLimit> limits = {});

}  // namespace csgen::testing
