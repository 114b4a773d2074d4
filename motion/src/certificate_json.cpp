#include "csgen/motion/certificate_json.h"

#include <nlohmann/json.hpp>

namespace csgen {
namespace {

std::string var_name(int v) { return std::string(v % 2 == 0 ? "x" : "y") + std::to_string(v / 2); }

nlohmann::json exact_vector(const std::vector<Rational>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& x : v) a.push_back(to_exact_string(x));
  return a;
}

}  // namespace

nlohmann::json polynomial_to_json(const QuadraticPolynomial& p) {
  nlohmann::json terms = nlohmann::json::array();
  for (const Term& t : p.terms()) {
    nlohmann::json term = {to_exact_string(t.c)};
    if (t.i >= 0) term.push_back(var_name(t.i));
    if (t.j >= 0) term.push_back(var_name(t.j));
    terms.push_back(term);
  }
  return terms;
}

nlohmann::json slice_to_json(const Slice& s) {
  nlohmann::json j = {{"label", s.label}, {"terms", polynomial_to_json(s.poly)}};
  if (s.kind == Slice::Kind::Linear) {
    j["kind"] = "linear";
  } else {
    j["kind"] = "joint_half_tangent";
    j["joint"] = s.joint;
    j["t"] = to_exact_string(s.value);
  }
  return j;
}

nlohmann::json state_certificate_to_json(const StateCertificate& cert, const ConstraintSystem& system) {
  nlohmann::json j;
  j["kind"] = cert.kind == StateCertificate::Kind::Exact ? "exact" : "box";
  j["cf"] = nlohmann::json::array();
  for (const auto& pc : cert.cf) j["cf"].push_back(to_string(pc));
  j["dimension"] = cert.dimension;
  nlohmann::json vars = nlohmann::json::array();
  for (std::size_t v = 0; v < system.variable_count(); ++v) vars.push_back(var_name(int(v)));
  j["variables"] = vars;
  nlohmann::json eqs = nlohmann::json::array();
  for (const auto& e : system.equations()) eqs.push_back({{"label", e.label}, {"terms", polynomial_to_json(e.poly)}});
  j["system"] = eqs;
  j["redundant_incidences"] = system.incidences().redundant();
  if (cert.kind == StateCertificate::Kind::Exact) {
    nlohmann::json vs = nlohmann::json::array();
    for (const auto& p : cert.exact_vertices) vs.push_back({to_exact_string(p.x), to_exact_string(p.y)});
    j["vertices"] = vs;
    return j;
  }
  nlohmann::json slices = nlohmann::json::array();
  for (const auto& s : cert.slices) slices.push_back(slice_to_json(s));
  j["slices"] = slices;
  nlohmann::json box = nlohmann::json::array();
  for (std::size_t i = 0; i < cert.box.size(); ++i) {
    box.push_back({to_exact_string(cert.box.lo[i]), to_exact_string(cert.box.hi[i])});
  }
  j["box"] = box;
  j["centre"] = exact_vector(cert.centre);
  // The preconditioner is not written (files before 2026-12-22 have it):
  // any preconditioner makes the test sound, and the checker takes its own,
  // the float inverse of the Jacobian at the centre (as for the pieces).
  j["precision_bits"] = cert.precision_bits;
  j["predicates"] = {{"from_equations", cert.predicates.from_equations},
                     {"interval", cert.predicates.interval},
                     {"forced", cert.predicates.forced}};
  return j;
}

}  // namespace csgen
