#pragma once
// Joint states (paper §II, DESIGN.md §4): "0" straight; "+"/"++" when the
// links form an obtuse/acute angle on the + (left, counter-clockwise) side;
// "-"/"--" on the - side. Acute means interior angle < 90 degrees; a right
// angle counts as obtuse. A fold (turn of 180 degrees) is reported as such.

#include <optional>
#include <string_view>
#include <vector>

#include "csgen/kernel/contact_predicates.h"

namespace csgen {

enum class JointState { MinusMinus, Minus, Straight, Plus, PlusPlus, Folded };
std::string_view to_string(JointState s);  // "--", "-", "0", "+", "++", "fold"

// State of joint vj (1 <= j <= n-1); nullopt when the source cannot decide.
template <class S>
std::optional<JointState> joint_state(const S& s, std::size_t j) {
  // turn = cross(u, w) with u = p_j - p_(j-1), w = p_(j+1) - p_j;
  // u.w has the sign of -dot(p_j; p_(j-1), p_(j+1)); u.w < 0 <=> acute.
  Sign turn = s.orientation(vertex_b(j - 1), vertex_b(j), vertex_b(j + 1));
  Sign along = negate(s.dot(vertex_b(j), vertex_b(j - 1), vertex_b(j + 1)));
  if (!is_certain(turn) || !is_certain(along)) return std::nullopt;
  if (turn == Sign::Zero) return along == Sign::Positive ? JointState::Straight : JointState::Folded;
  bool acute = along == Sign::Negative;
  if (turn == Sign::Positive) return acute ? JointState::PlusPlus : JointState::Plus;
  return acute ? JointState::MinusMinus : JointState::Minus;
}

template <class S>
std::vector<std::optional<JointState>> joint_states(const S& s) {
  std::vector<std::optional<JointState>> out;
  const std::size_t n = s.chain().links();
  for (std::size_t j = 1; j < n; ++j) out.push_back(joint_state(s, j));
  return out;
}

}  // namespace csgen
