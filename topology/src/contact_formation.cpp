#include "csgen/topology/contact_formation.h"

#include <algorithm>

#include "csgen/kernel/input_error.h"

namespace csgen {

ContactFormation::ContactFormation(std::vector<PrincipalContact> pcs) : pcs_(std::move(pcs)) {
  std::sort(pcs_.begin(), pcs_.end());
  pcs_.erase(std::unique(pcs_.begin(), pcs_.end()), pcs_.end());
}

bool ContactFormation::contains(const PrincipalContact& pc) const {
  return std::binary_search(pcs_.begin(), pcs_.end(), pc);
}

std::string to_string(const ContactFormation& cf) {
  std::string s = "{";
  for (std::size_t i = 0; i < cf.cardinality(); ++i) {
    if (i) s += ", ";
    s += to_string(cf.pcs()[i]);
  }
  return s + "}";
}

namespace {
std::vector<std::string> split_pcs(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == '{' || c == '}' || c == ',' || c == ' ' || c == '\t' || c == '\n') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}
}  // namespace

ContactFormation parse_contact_formation(const std::vector<std::string>& pcs, const Scene& scene,
                                         const std::string& file, const std::string& place) {
  if (pcs.empty()) throw InputError(file, place, "a contact formation needs at least one PC");
  std::vector<PrincipalContact> out;
  for (std::size_t i = 0; i < pcs.size(); ++i) {
    PrincipalContact pc = parse_principal_contact(pcs[i], scene, file, place);
    if (std::find(out.begin(), out.end(), pc) != out.end()) {
      throw InputError(file, place, "PC \"" + pcs[i] + "\" is given twice");
    }
    out.push_back(pc);
  }
  return ContactFormation(std::move(out));
}

ContactFormation parse_contact_formation(std::string_view text, const Scene& scene, const std::string& file,
                                         const std::string& place) {
  return parse_contact_formation(split_pcs(text), scene, file, place);
}

std::vector<Seed> parse_seeds(const Scene& scene) {
  std::vector<Seed> seeds;
  for (const auto& spec : scene.seeds) {
    seeds.push_back({parse_contact_formation(spec.pcs, scene, scene.source, spec.place + ".cf"), &spec});
  }
  return seeds;
}

}  // namespace csgen
