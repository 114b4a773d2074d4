// Classifies a configuration exactly and certifies the paper's seed state,
// through the installed facade <csgen/csgen.h> only.

#include <csgen/csgen.h>

#include <cstdio>

int main() {
  const csgen::Scene scene = csgen::load_scene("paper");

  // The paper's seed CF {v0-e0, v1-e1, v2-e2} (Tang & Xiao 2007, Fig. 10),
  // certified from the scene's own seed guess.
  const csgen::ContactFormation seed = csgen::parse_cf(scene, "{v0-e0, v1-e1, v2-e2}");
  const csgen::CertifyResult state = csgen::certify(scene, seed, scene.seeds.at(0).guess);
  if (!state.certified) {
    std::printf("seed not certified: %s\n", state.reason.c_str());
    return 1;
  }
  std::printf("certified %s: dimension %d, %s certificate\n", csgen::to_string(seed).c_str(), state.certificate->dimension,
              state.certificate->kind == csgen::StateCertificate::Kind::Exact ? "exact" : "Krawczyk box");

  // A configuration of the one-link segment scene built in code: a segment
  // of length 5/2 against the triangle (0,0), (6,0), (2,3), its end v0 on
  // the bottom edge at (3, 0), pointing straight down: exactly {e0-v0}.
  const csgen::Scene triangle = csgen::make_scene({{0, 0}, {6, 0}, {2, 3}}, {csgen::Rational(5, 2)}, {}, "triangle");
  const csgen::ClassifyReport c = csgen::classify_configuration(triangle, csgen::parse_vertices("3,0 3,-5/2"));
  std::printf("classified %s, %s\n", csgen::to_string(c.cf).c_str(), c.free ? "free" : "not free");

  // Bad input is an InputError with the command line's one-line message.
  try {
    csgen::parse_cf(triangle, "{v7-e0}");
  } catch (const csgen::InputError& e) {
    std::printf("bad input: %s\n", e.what());
  }
  return c.cf == csgen::parse_cf(triangle, "{e0-v0}") ? 0 : 1;
}
