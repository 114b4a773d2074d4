#pragma once
// The independent certificate checker (DESIGN.md §5): re-verifies every
// state and transition certificate of a csgen-graph/1 file from the file
// alone, trusting nothing the generator computed. Uses kernel/ only.

#include <cstddef>
#include <string>
#include <vector>

namespace csgen::proofs {

struct VerifyOptions {
  bool all = false;     // report every failure, not just the first
  int threads = 1;      // transitions checked in parallel
};

struct VerifyFailure {
  std::string item;    // "state 12 {v0-e0}", "transition 40 (3 -> 7)"
  std::string reason;
};

struct VerifyReport {
  bool ok = false;
  std::size_t states = 0, transitions = 0, segments = 0, pieces = 0;
  std::size_t states_failed = 0, transitions_failed = 0;
  std::vector<VerifyFailure> failures;  // in file order; one unless options.all
  double seconds = 0;
};

// Throws InputError (naming the file, the place and the problem) when the
// file cannot be read as a csgen-graph/1 file within the checker's limits.
VerifyReport verify_graph_file(const std::string& path, const VerifyOptions& options = {});

}  // namespace csgen::proofs
