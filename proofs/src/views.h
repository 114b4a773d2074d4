#pragma once
// The fields of a csgen-graph/1 file that pictures and users read beside
// the certificates: float views, labels, drawn samples, the motion's
// description, seed flags and the statistics that can be recounted
// (DESIGN §6: verify exits 0 only when every one agrees with the certified
// data). Each check returns why it fails, or nothing.

#include <optional>
#include <string>
#include <vector>

#include "classify.h"
#include "graph_file.h"

namespace csgen::proofs {

// How far a float view may lie from the certified box or point: 2^-48 S,
// with S the largest |coordinate| of A's vertices plus the chain's length.
// (No configuration touching A has a coordinate beyond S, and rounding one
// to a double and printing it moves it by at most 2^-52 S: a view off by
// more was not drawn from the certificate.)
Rational float_view_slack(const Scene& scene);

// A state's (or representative's) float view lies within the slack of its
// box or exact point; the certificate's copies of the CF and the dimension
// are the state's.
std::optional<std::string> state_view_problem(const FileState& s, const Rational& slack);

// The labels the file gives against the checker's own (`found`): each the
// same, or the file's "undecided" ("?" for a joint) where the generator's
// box could not tell.
std::optional<std::string> label_problem(const StateViews& file, const ViewLabels& found);

// Drawn samples, in path order, each within the slack of a piece's tube
// (a later piece than the previous sample's, or the same).
std::optional<std::string> samples_problem(const std::vector<FileSegment>& path, const std::vector<std::vector<Rational>>& samples,
                                           const Rational& slack);

// `categories` and `motion` are what the (checked) changes say.
std::optional<std::string> transition_view_problem(const FileTransition& t);

// A state is flagged `seed` exactly when its CF is one of the scene's seeds
// or an automatic seed the statistics list as certified.
std::optional<std::string> seed_problem(const GraphFile& file, const FileState& s);

// The statistics' counts of states, transitions and states by cardinality
// are the file's.
std::optional<std::string> stats_problem(const GraphFile& file);

}  // namespace csgen::proofs
