#pragma once
// Reading a csgen-graph/1 file as untrusted input: every field is checked
// for type, range and size (the caps below) and converted to the checker's
// own exact types; anything else is an InputError naming the place.

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "csgen/kernel/scene.h"
#include "krawczyk.h"
#include "model.h"

namespace csgen::proofs {

struct Reader;  // reader.h

struct Limits {
  std::size_t max_states = 100000;
  std::size_t max_transitions = 1000000;
  std::size_t max_segments = 1024;     // per transition
  std::size_t max_pieces = 200000;     // per segment
  std::size_t max_terms = 64;          // per polynomial
  std::size_t max_slices = 64;
  std::size_t max_representatives = 64;  // per state
  std::size_t max_samples = 4096;        // drawn configurations per transition or join
  int max_precision_bits = 1024;
};

struct FileChange {
  std::string action;  // keep, change, remove
  Pc from, to;
  int category = 0;
};

struct FilePiece {
  Tube tube;
  // What the generator found for K and q'(s) there: optional claims (files
  // before 2026-12-22 carry them), checked to hold the checker's own, which
  // are what the checker goes on with.
  std::optional<RBox> image;
  std::optional<RBox> velocity;
  int precision_bits = 53;
};

struct FileSegment {
  std::set<Pc> holds;
  std::optional<std::set<Pc>> end_cf;
  int end_side = 0;  // +1: s = 1, -1: s = 0
  std::vector<Row> rows;
  std::vector<FilePiece> pieces;
  RBox end_box;
  bool end_tightened = false;
  std::vector<Rational> end_centre;
};

// A witness path as the file gives it: segments and the endpoint's box.
struct FileWitness {
  std::vector<FileSegment> segments;
  // nullopt: the file gives no endpoint box, which then is where the path
  // is known to end (the last segment's end box or enclosure); a tightened
  // endpoint always has one.
  std::optional<RBox> endpoint;
  bool endpoint_tightened = false;
  std::vector<Rational> endpoint_centre;
};

// A CF-compliant path from representative `from` of a state to its
// representative `to` (DESIGN §6 regions).
struct FileJoin {
  int from = 0, to = 0;
  FileWitness witness;
  std::vector<std::vector<Rational>> samples;  // drawn; each x0, y0, x1, ... (views.cpp checks them)
};

// A graph file's fields that pictures and users read beside the
// certificates: read exactly (the values their decimal text denotes) and
// checked against the certified data in views.cpp. Absent ones are not
// checked (and not drawn).
struct StateViews {
  std::optional<std::vector<Rational>> vertices;  // the float view, x0, y0, x1, ...
  std::optional<bool> seed;
  std::optional<std::vector<std::string>> joint_states, b_labels;
  std::optional<std::set<Pc>> certificate_cf;  // the certificate's copy of the CF
  std::optional<int> certificate_dimension;
};

struct FileState {
  int id = 0;
  std::set<Pc> cf;
  int dimension = 0;
  bool exact = false;
  std::vector<Rational> vertices;  // exact: x0, y0, x1, ...
  std::vector<Poly> system, slices;
  RBox box;
  std::vector<Rational> centre;
  StateViews views;
  // Representatives 1, 2, ... of the same CF (this one is 0), each with its
  // own certificate.
  std::vector<FileState> representatives;
  const FileState& representative(int k) const { return k == 0 ? *this : representatives[std::size_t(k - 1)]; }
  // Regions as the file lists them, and the joins they must follow from.
  std::vector<std::vector<int>> regions;
  std::vector<FileJoin> joins;
};


struct FileTransition {
  int id = 0, from = 0, to = 0;
  int from_representative = 0;  // whose certificate the witness starts at (-1 with reverse_of)
  int reverse_of = -1;          // >= 0: certified as that transition run backwards (no witness here)
  std::string kind;  // arrival, departure
  std::vector<FileChange> changes;
  bool certified = false;
  int from_region = -1, to_region = -1;  // -1: not given
  FileWitness witness;
  // Drawn and read beside the certificate (views.cpp checks them).
  std::optional<std::vector<int>> categories;
  std::optional<std::string> motion;
  std::vector<std::vector<Rational>> samples;
};

// The file's statistics that can be recounted (the rest is the generator's
// account of its search: not read).
struct FileStats {
  std::optional<long> states, transitions;
  std::optional<std::map<int, long>> states_by_cardinality;
  std::set<std::set<Pc>> automatic_seeds;  // stats.seeds entries with automatic and certified true
};

class GraphFile {
 public:
  GraphFile(const std::string& path, const Limits& limits = {});
  // A file already parsed (exact numbers kept as text); `path` names it in errors.
  GraphFile(nlohmann::json root, const std::string& path, const Limits& limits = {});
  // A file read as a stream (parse_json_exact_streaming over "transitions"):
  // `header` holds the members written before the transitions, which must
  // include the format, the scene and the states; each transition is then
  // converted as it arrives (convert_transition) and finish_stream reads
  // what follows them (the statistics).
  struct Streamed {};
  GraphFile(const nlohmann::json& header, const std::string& path, const Limits& limits, Streamed);
  // Whether the members read so far let a streamed file be read that way.
  static bool header_complete(const nlohmann::json& before);
  void finish_stream(const nlohmann::json& root, std::size_t transitions);

  const Scene& scene() const { return scene_; }
  std::size_t state_count() const { return states_.size(); }
  std::size_t transition_count() const { return transitions_json_ ? transitions_json_->size() : streamed_transitions_; }
  const FileState& state(std::size_t i) const { return states_[i]; }
  const FileStats& stats() const { return stats_; }
  // Converted on demand (the file's transitions are most of it), and the
  // transition's JSON released once converted, so the DOM shrinks as the
  // check goes and its teardown is spread over the workers. Safe to call
  // from several threads for distinct i; each i once.
  FileTransition take_transition(std::size_t i);
  // Transition i from its own JSON (a streamed file's element). Thread-safe.
  FileTransition convert_transition(const nlohmann::json& tj, std::size_t i) const;

 private:
  void read_states(const nlohmann::json& root);
  void read_stats(const Reader& r, const nlohmann::json& stats);

  std::string path_;
  Limits limits_;
  nlohmann::json root_;
  Scene scene_;
  std::vector<FileState> states_;
  FileStats stats_;
  nlohmann::json* transitions_json_ = nullptr;
  std::size_t streamed_transitions_ = 0;
};

}  // namespace csgen::proofs
