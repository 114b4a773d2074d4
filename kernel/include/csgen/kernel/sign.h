#pragma once
// Signs and three-valued truth, the common currency of all predicates.
//
// An exact predicate answers Negative, Zero or Positive. A predicate evaluated
// over an interval box answers a certified sign or Uncertain, never a guess.

#include <string_view>

namespace csgen {

enum class Sign : signed char { Negative = -1, Zero = 0, Positive = 1, Uncertain = 2 };

inline bool is_certain(Sign s) { return s != Sign::Uncertain; }
inline Sign negate(Sign s) {
  switch (s) {
    case Sign::Negative: return Sign::Positive;
    case Sign::Positive: return Sign::Negative;
    default: return s;
  }
}
inline Sign multiply(Sign a, Sign b) {
  if (a == Sign::Uncertain || b == Sign::Uncertain) return Sign::Uncertain;
  return static_cast<Sign>(static_cast<int>(a) * static_cast<int>(b));
}
inline Sign sign_of_int(long v) { return v < 0 ? Sign::Negative : (v > 0 ? Sign::Positive : Sign::Zero); }
std::string_view to_string(Sign s);

// Three-valued truth (Kleene logic): Unknown when an uncertain sign decides it.
enum class Tri : unsigned char { False, True, Unknown };

inline Tri tri(bool b) { return b ? Tri::True : Tri::False; }
inline Tri tri_not(Tri a) {
  return a == Tri::Unknown ? Tri::Unknown : (a == Tri::True ? Tri::False : Tri::True);
}
inline Tri tri_and(Tri a, Tri b) {
  if (a == Tri::False || b == Tri::False) return Tri::False;
  if (a == Tri::True && b == Tri::True) return Tri::True;
  return Tri::Unknown;
}
inline Tri tri_or(Tri a, Tri b) {
  if (a == Tri::True || b == Tri::True) return Tri::True;
  if (a == Tri::False && b == Tri::False) return Tri::False;
  return Tri::Unknown;
}
// "s is one of the signs in the mask", Unknown when s is Uncertain.
inline Tri sign_is(Sign s, Sign wanted) {
  return s == Sign::Uncertain ? Tri::Unknown : tri(s == wanted);
}
inline Tri sign_is_not(Sign s, Sign unwanted) { return tri_not(sign_is(s, unwanted)); }

// Lazy conjunction/disjunction: the second operand is evaluated only when the
// first does not already decide (saves predicate evaluations).
template <class F>
Tri tri_and_then(Tri a, F&& b) {
  return a == Tri::False ? Tri::False : tri_and(a, b());
}
template <class F>
Tri tri_or_else(Tri a, F&& b) {
  return a == Tri::True ? Tri::True : tri_or(a, b());
}

std::string_view to_string(Tri t);

}  // namespace csgen
