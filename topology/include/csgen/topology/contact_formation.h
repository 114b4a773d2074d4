#pragma once
// A contact formation: the sorted set of principal contacts, "{v0-e0, v1-e1}".

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "csgen/topology/principal_contact.h"

namespace csgen {

class ContactFormation {
 public:
  ContactFormation() = default;
  explicit ContactFormation(std::vector<PrincipalContact> pcs);  // sorts, drops duplicates
  ContactFormation(std::initializer_list<PrincipalContact> pcs)
      : ContactFormation(std::vector<PrincipalContact>(pcs)) {}

  std::size_t cardinality() const { return pcs_.size(); }
  bool empty() const { return pcs_.empty(); }
  const std::vector<PrincipalContact>& pcs() const { return pcs_; }
  auto begin() const { return pcs_.begin(); }
  auto end() const { return pcs_.end(); }
  bool contains(const PrincipalContact& pc) const;

  friend auto operator<=>(const ContactFormation&, const ContactFormation&) = default;
  friend bool operator==(const ContactFormation&, const ContactFormation&) = default;

 private:
  std::vector<PrincipalContact> pcs_;
};

std::string to_string(const ContactFormation& cf);  // "{v0-e0, v1-e1, v2-e2}"

// Parses "{v0-e0, v1-e1}" (braces optional, commas or blanks between PCs) or
// the PC strings of a JSON list. Throws InputError naming the bad PC; a PC
// given twice is an error.
ContactFormation parse_contact_formation(std::string_view text, const Scene& scene, const std::string& file,
                                         const std::string& place);
ContactFormation parse_contact_formation(const std::vector<std::string>& pcs, const Scene& scene,
                                         const std::string& file, const std::string& place);

// The scene's seeds with their CFs parsed and checked against the scene.
struct Seed {
  ContactFormation cf;
  const SeedSpec* spec;
};
std::vector<Seed> parse_seeds(const Scene& scene);

}  // namespace csgen
