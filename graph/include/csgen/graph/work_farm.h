#pragma once
// Spreading a BFS round's hypotheses over several processes (csgen-mpi's MPI
// ranks, issue 17). Every process runs the same generate_graph with the same
// options and so makes the same farm calls, with the same counts, in the same
// order; each item is computed once, on whichever process asks for it first
// (dynamic load balancing), and every process continues from the same
// results, so the graph is the one a single process builds. Rank 0 owns the
// graph: only it receives what only the graph file needs (witness text).
// No MPI here: the MPI implementation lives with the csgen-mpi binary.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace csgen {

// One item's result as bytes.
struct FarmItem {
  std::string shared;  // to every process (what the BFS decides from)
  std::string owner;   // to rank 0 only (the witness's graph-file text)
};

struct FarmWork {
  std::size_t count = 0;
  // The tasks' identity (a hash of what they are, in order): every process
  // must pass the same, or the processes have left each other's step (an
  // internal error, not a graph).
  std::uint64_t fingerprint = 0;
  std::function<FarmItem(std::size_t)> run;   // item k, on any worker thread of any process
  std::function<void()> begin_worker, end_worker;  // around each worker thread's items
  std::function<std::string()> statistics;    // on each process but rank 0, after its items
  std::function<void(const std::string&)> absorb;  // on rank 0, once per other process's statistics
};

class WorkFarm {
 public:
  virtual ~WorkFarm() = default;
  virtual int rank() const = 0;  // 0 owns the graph
  virtual int size() const = 0;  // processes
  // Every item computed once somewhere, on up to `threads` threads per
  // process; all of them returned in index order (owner parts empty except
  // on rank 0).
  virtual std::vector<FarmItem> map(const FarmWork& work, int threads) = 0;
  // Whether every process passes true (a collective call: every process
  // makes it), e.g. that each could read its input.
  virtual bool all(bool mine) = 0;
};

}  // namespace csgen
