#pragma once
// How a hypothesised LN CF comes from CF_i (paper §V.A, §V.B): each PC of
// CF_i is kept, changed to a neighbouring PC, or removed; a change either
// gains a constraint ("up": v-e/e-v -> v-v/e-e, reached at the end of an
// arrival) or loses one ("down": v-v/e-e -> v-e/e-v, at the start of a
// departure). The paper's eight categories of required link motion:
//   1 v-e -> e-e (rotate about A's vertex)   2 e-e -> v-e (tilt about A's vertex)
//   3 e-v -> e-e (rotate about B's vertex)   4 e-e -> e-v (rotate about B's vertex)
//   5 v-v -> e-v (slide along A's edge)      6 e-v -> v-v (slide along A's edge)
//   7 v-e -> v-v (slide along the link)      8 v-v -> v-e (slide along the link)

#include <optional>
#include <string>
#include <vector>

#include "csgen/motion/constraint_system.h"
#include "csgen/motion/polynomial.h"
#include "csgen/topology/contact_formation.h"

namespace csgen {

struct PcChange {
  enum class Action { Keep, Change, Remove };
  Action action = Action::Keep;
  PrincipalContact from{};
  PrincipalContact to{};  // Action::Change
  int category = 0;       // 1..8 for changes
  bool up() const { return action == Action::Change && (category == 1 || category == 3 || category == 6 || category == 7); }
  bool down() const { return action == Action::Remove || (action == Action::Change && !up()); }
};
std::string describe(const PcChange& c);  // "v0-e0 -> v0-v0 (category 7)", "remove v2-e2", "keep v1-e1"

struct ChangeAssignment {
  enum class Direction { Arrival, Departure, Mixed };
  std::vector<PcChange> changes;  // one per PC of CF_i
  Direction direction = Direction::Mixed;
  int ups() const;
  int downs() const;
};
std::string to_string(ChangeAssignment::Direction d);

// The ways CF_j arises from CF_i by keep/change/remove: every PC of CF_j not in
// CF_i is the change of a neighbouring PC of CF_i not in CF_j (injectively);
// the PCs of CF_i left over are removed. Usually exactly one.
std::vector<ChangeAssignment> change_assignments(const Scene& scene, const ContactFormation& cf_i,
                                                 const ContactFormation& cf_j);

// The progress function of an up change and its value at the new contact:
// with the from-PC's own equation kept, progress = target holds exactly when
// the to-PC's contact is made.
//   7: (a - pk).(p(k+1) - pk)      target l^2 (to v(k+1)) or 0 (to vk)
//   1: cross(e, p(k+1) - pk)       target 0 (link parallel to the edge through a)
//   6: (pj - ea).(eb - ea)         target 0 (at ea) or |e|^2 (at eb)
//   3: cross(e, po - ea)           target 0 (the link's other end po on the line)
struct ArrivalProgress {
  QuadraticPolynomial phi;
  Rational target;
  std::string label;
};
ArrivalProgress arrival_progress(const Scene& scene, const PcChange& change);

// The up changes whose progress rows drive an arrival (indices into
// a.changes). Usually every up change. When the rows are dependent (DESIGN
// §5: several PCs change at one instant but the manifold loses fewer
// dimensions than there are changes, e.g. two links through two rims on one
// line reaching that line together), the first subset of as many changes as
// dimensions lost whose changes alone already give a system of CF_j's
// dimension; the other changes are implied at the end (the checker derives
// them from the end's equations and strict facts of its box). nullopt, with
// `why`, when CF_j does not have fewer dimensions than CF_i or no subset
// reaches CF_j's dimension.
// CF_i with only the given changes made (indices into a.changes; the other
// changes' PCs as they were, removals made).
ContactFormation with_changes(const ChangeAssignment& a, const std::vector<std::size_t>& applied);
std::optional<std::vector<std::size_t>> driving_changes(const Scene& scene, const ConstraintSystem& sys_i,
                                                        const ConstraintSystem& sys_j, const ChangeAssignment& a,
                                                        std::string& why);

// Where a turn (categories 1 and 3) pivots, as a function of the
// configuration: 1, A's vertex a along link k, (a - pk).(p(k+1) - pk); 3, the
// chain vertex j along A's edge e, (pj - ea).(eb - ea); `middle` is its value
// with the pivot half-way (l^2 / 2, |e|^2 / 2). Holding it makes a turn a
// rotation about a fixed point; moving it first is the CF-compliant
// preparation a turn may need (slide the link along the vertex so that the
// part that swings fits). nullopt for other changes.
struct TurnPivot {
  QuadraticPolynomial where;
  Rational middle;
};
std::optional<TurnPivot> turn_pivot(const Scene& scene, const PcChange& change);

// The rows replacing a down change's from-PC in a departure: the to-PC's
// equation stays in CF_j's system; each progress row phi starts at `start`
// (its value on the from-PC's contact, exactly) and moves by `direction`
// times a small amount; `signs_free` rows may move either way.
//   8: (a - pk).(p(k+1) - pk) from l^2 or 0, into the link
//   5: (pj - ea).(eb - ea) from 0 or |e|^2, into the edge
//   2: cross(e, p(k+1) - pk) from 0 (tilt either way)
//   4: cross(e, po - ea) from 0, po to A's exterior side
//   remove v-e: cross(p(k+1) - pk, a - pk) from 0 (either way)
//   remove e-v: cross(e, pj - ea) from 0, to the exterior side
//   remove e-e: cross(e, pk - ea), cross(e, p(k+1) - ea) from 0, to the exterior side
//   remove v-v: pj - a (two rows) from 0, along a lift direction
struct DepartureProgress {
  std::vector<QuadraticPolynomial> phi;
  std::vector<Rational> start;
  std::vector<int> direction;  // +1 / -1, or 0 when either way may work
  std::string label;
};
DepartureProgress departure_progress(const Scene& scene, const PcChange& change);

}  // namespace csgen
