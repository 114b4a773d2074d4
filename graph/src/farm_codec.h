#pragma once
// Internal to graph/: a hypothesis's outcome and the search counters as bytes,
// for WorkFarm (csgen-mpi). Doubles travel as their bits, so every process
// decides from the same numbers a single process would; the witness itself
// travels as its graph-file text (compressed), never as a path object.

#include <string>
#include <string_view>
#include <vector>

#include "csgen/kernel/byte_codec.h"
#include "csgen/motion/krawczyk.h"
#include "csgen/motion/transition.h"

namespace csgen::farm {

// The outcome without its path (status, reason, assignment, variant, end,
// up to 12 samples chosen as GraphBuilder::add_transition chooses them).
std::string encode_outcome(const TransitionOutcome& o);
TransitionOutcome decode_outcome(std::string_view bytes);

// The search counters a worker process accumulated.
std::string encode_counters(const KrawczykStats& k, const TransitionStats& t);
void decode_counters(std::string_view bytes, KrawczykStats& k, TransitionStats& t);

// The 12 drawing samples a transition keeps of an outcome's samples.
std::vector<std::vector<double>> drawing_subset(const std::vector<std::vector<double>>& samples);

// Configurations as bytes (doubles as their bits) and back; decode_samples
// throws std::runtime_error on bytes that are not such a list.
std::string encode_samples(const std::vector<std::vector<double>>& samples);
std::vector<std::vector<double>> decode_samples(std::string_view bytes, const char* what);

}  // namespace csgen::farm
