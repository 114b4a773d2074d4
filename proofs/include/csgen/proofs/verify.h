#pragma once
// The independent certificate checker (DESIGN.md §5): re-verifies every
// state and transition certificate of a csgen-graph/1 file from the file
// alone, trusting nothing the generator computed. Uses kernel/ only.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace csgen::proofs {

struct VerifyOptions {
  bool all = false;     // report every failure, not just the first
  int threads = 1;      // transitions checked in parallel
  // The user's own scene file (or "paper"): the file's embedded scene must
  // equal it exactly (numbers compared as the exact values they write).
  std::string scene;
  // Several processes checking one graph file (csgen-mpi verify --mpi):
  // each reads the file and checks the states; of the transitions each
  // checks those `claim(i)` grants it (asked in file order, on the thread
  // that reads the file), and `gather` hands its results to the process
  // that reports (`owner`), which gets every other's and reports on all.
  // Null: this process checks everything.
  struct Distribution {
    std::function<bool(std::size_t)> claim;
    std::function<std::vector<std::string>(const std::string& mine)> gather;  // the owner: the others' parts
    bool owner = true;
  };
  const Distribution* distribution = nullptr;
};

struct VerifyFailure {
  std::string item;    // "state 12 {v0-e0}", "transition 40 (3 -> 7)"
  std::string reason;
};

// For a csgen-validation/1 report (csgen validate): what was re-checked.
struct ValidationCheck {
  std::size_t states = 0, edges = 0;                   // items in the report
  std::size_t confirmed_states = 0, elsewhere_states = 0, confirmed_edges = 0;  // their certificates checked
  std::size_t refutations_checked = 0;                 // refutations recomputed from the report
  std::size_t refutations_not_checked = 0;             // (pruning rules, crossings, inside A: not re-checked)
};

struct VerifyReport {
  bool ok = false;
  std::string format = "csgen-graph/1";
  ValidationCheck validation;  // format csgen-validation/1
  std::size_t states = 0, transitions = 0, segments = 0, pieces = 0;
  std::size_t states_failed = 0, transitions_failed = 0;
  std::vector<VerifyFailure> failures;  // in file order; one unless options.all
  double seconds = 0;
};

// Throws InputError (naming the file, the place and the problem) when the
// file cannot be read as a csgen-graph/1 file within the checker's limits.
// A csgen-validation/1 report (csgen validate) is checked too: every
// confirmation's certificate or witness, the claims behind "confirmed"
// (within the tolerance of the given configuration), the summary's counts,
// and the refutations that rest on exact arithmetic of the report's numbers.
VerifyReport verify_graph_file(const std::string& path, const VerifyOptions& options = {});

}  // namespace csgen::proofs
