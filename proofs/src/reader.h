#pragma once
// The checker's reader of untrusted JSON: every accessor checks type, range
// and size and names the place it reads (an InputError, exit 2).

#include <nlohmann/json.hpp>

#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"
#include "graph_file.h"

namespace csgen::proofs {

using json = nlohmann::json;

// A reader of one file: every accessor names the place it reads.
struct Reader {
  const std::string& file;
  const Limits& limits;
  std::size_t variables = 0;  // 2 (n + 1)

  [[noreturn]] void fail(const std::string& place, const std::string& problem) const { throw InputError(file, place, problem); }

  const json& member(const json& j, const std::string& key, const std::string& place) const {
    if (!j.is_object()) fail(place, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) fail(place, "missing \"" + key + "\"");
    return *it;
  }
  const json* optional_member(const json& j, const std::string& key) const {
    auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  const json& array(const json& j, const std::string& place, std::size_t max) const {
    if (!j.is_array()) fail(place, "expected an array");
    if (j.size() > max) fail(place, "has " + std::to_string(j.size()) + " entries (at most " + std::to_string(max) + " accepted)");
    return j;
  }
  long integer(const json& j, const std::string& place, long lo, long hi) const {
    if (!j.is_number_integer() && !j.is_number_unsigned()) fail(place, "expected an integer");
    // (An unsigned value beyond long, e.g. 2^64 - 1, named as it is written,
    // not as the negative long it would convert to.)
    if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
      fail(place, "value " + std::to_string(j.get<unsigned long long>()) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    const long v = j.get<long>();
    if (v < lo || v > hi) fail(place, "value " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool boolean(const json& j, const std::string& place) const {
    if (!j.is_boolean()) fail(place, "expected true or false");
    return j.get<bool>();
  }
  std::string string(const json& j, const std::string& place) const {
    if (!j.is_string()) fail(place, "expected a string");
    return j.get<std::string>();
  }
  Rational number(const json& j, const std::string& place) const { return json_exact_number(j, file, place); }

  // The common case, all strings that parse, without spelling out places;
  // false on anything else, which then goes the way that names the place.
  bool try_numbers(const json& j, std::size_t count, std::vector<Rational>& out) const {
    if (!j.is_array() || j.size() != count) return false;
    out.clear();
    out.reserve(count);
    for (const json& x : j) {
      if (!x.is_string()) return false;
      ParsedNumber p = parse_exact_number(x.get_ref<const std::string&>());
      if (!p.value) return false;
      out.push_back(std::move(*p.value));
    }
    return true;
  }
  std::vector<Rational> numbers(const json& j, const std::string& place, std::size_t count) const {
    std::vector<Rational> out;
    if (try_numbers(j, count, out)) return out;
    array(j, place, count);
    if (j.size() != count) fail(place, "expected " + std::to_string(count) + " numbers, found " + std::to_string(j.size()));
    out.clear();
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(number(j[i], place + "[" + std::to_string(i) + "]"));
    return out;
  }

  RBox box(const json& j, const std::string& place) const {
    array(j, place, variables);
    if (j.size() != variables) fail(place, "expected " + std::to_string(variables) + " intervals, found " + std::to_string(j.size()));
    RBox b;
    b.lo.reserve(j.size());
    b.hi.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      auto p = [&] { return place + "[" + std::to_string(i) + "]"; };
      std::vector<Rational> lh;
      if (!try_numbers(j[i], 2, lh)) lh = numbers(j[i], p(), 2);
      if (lh[0] > lh[1]) fail(p(), "lower bound above upper bound");
      b.lo.push_back(std::move(lh[0]));
      b.hi.push_back(std::move(lh[1]));
    }
    return b;
  }

  int variable(const json& j, const std::string& place) const {
    const std::string v = string(j, place);
    if (v.size() < 2 || v.size() > 6 || (v[0] != 'x' && v[0] != 'y')) fail(place, "expected a variable such as \"x0\"");
    for (std::size_t i = 1; i < v.size(); ++i)
      if (!std::isdigit(static_cast<unsigned char>(v[i]))) fail(place, "expected a variable such as \"x0\"");
    const int index = 2 * std::stoi(v.substr(1)) + (v[0] == 'y' ? 1 : 0);
    if (index >= int(variables)) fail(place, "variable " + v + " is not a coordinate of the chain");
    return index;
  }

  // [["c"], ["c", "x0"], ["c", "x0", "y1"], ...]
  Poly poly(const json& j, const std::string& place) const {
    array(j, place, limits.max_terms);
    std::vector<Term> terms;
    for (std::size_t t = 0; t < j.size(); ++t) {
      const std::string tp = place + "[" + std::to_string(t) + "]";
      const json& term = array(j[t], tp, 3);
      if (term.empty()) fail(tp, "empty term");
      Term m{number(term[0], tp + "[0]"), -1, -1};
      if (term.size() >= 2) m.i = variable(term[1], tp + "[1]");
      if (term.size() == 3) m.j = variable(term[2], tp + "[2]");
      terms.push_back(std::move(m));
    }
    return Poly::from_terms(std::move(terms));
  }

  // A CF written as one string, "{v0-e0, v1-e1}" (stats.seeds).
  std::set<Pc> cf_text(const json& j, const std::string& place, const Scene& scene) const {
    const std::string text = string(j, place);
    if (text.size() < 2 || text.front() != '{' || text.back() != '}') fail(place, "expected a CF such as \"{v0-e0, v1-e1}\"");
    std::set<Pc> out;
    std::size_t at = 1;
    while (at < text.size() - 1) {
      std::size_t end = text.find(", ", at);
      if (end == std::string::npos || end > text.size() - 1) end = text.size() - 1;
      const std::string name = text.substr(at, end - at);
      std::optional<Pc> pc = parse_pc(name, scene);
      if (!pc) fail(place, "not a PC of this scene: \"" + name.substr(0, 40) + "\"");
      if (!out.insert(*pc).second) fail(place, "repeated PC " + to_string(*pc));
      at = end + 2;
    }
    return out;
  }

  std::set<Pc> cf(const json& j, const std::string& place, const Scene& scene) const {
    array(j, place, 64);
    std::set<Pc> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string p = place + "[" + std::to_string(i) + "]";
      std::optional<Pc> pc = parse_pc(string(j[i], p), scene);
      if (!pc) fail(p, "not a PC of this scene: \"" + j[i].get<std::string>() + "\"");
      if (!out.insert(*pc).second) fail(p, "repeated PC " + to_string(*pc));
    }
    return out;
  }
};

}  // namespace csgen::proofs
