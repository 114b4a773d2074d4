#pragma once
// Checking a csgen-validation/1 report (csgen validate) from the report
// alone. Its certified items are rebuilt as a csgen-graph/1 graph (one state
// per CF, every certificate of that CF a representative; each confirmed
// edge a transition from the representative its witness starts at; each
// refuted duplicate a join) and checked like any graph file; then the
// report's own claims: "confirmed" means the certificate lies within the
// tolerance of the given configuration, the summary counts the verdicts,
// and refutations that rest on exact arithmetic of the report's numbers
// (link lengths, contacts apart, self loops, duplicate edges, refuted ends,
// CFs that are no LN neighbours) are recomputed.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "csgen/proofs/verify.h"
#include "graph_file.h"

namespace csgen::proofs {

// Names of a graph's items in failure lines (the report's own numbering).
struct ItemNames {
  std::vector<std::string> states, transitions;
};

// The graph check of verify_graph_file on a file already read.
VerifyReport verify_graph(GraphFile& file, const VerifyOptions& options, const ItemNames* names);

// PCs p and q share an element of one object and have adjacent elements of
// the other (paper §IV).
bool neighbouring(const Pc& p, const Pc& q, const Scene& scene);

VerifyReport verify_validation_report(nlohmann::json report, const std::string& path, const VerifyOptions& options);

}  // namespace csgen::proofs
