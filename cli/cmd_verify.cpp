// csgen verify FILE [--all] [--threads N] [--json] [--scene SCENE]
//
// The independent checker (proofs/): exit 0 when every certificate checks,
// 1 when one fails (the first failing item and why; --all lists all), 2 when
// the file cannot be read.

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <thread>
#include <iostream>
#include <memory>

#include "commands.h"
#include "farm.h"
#include "csgen/proofs/verify.h"

namespace csgen::cli {
namespace {

struct VerifyCliOptions {
  std::string graph;
  bool all = false, json = false, mpi = false;
  int threads = 1;
  std::string scene;
};

// --mpi: every rank reads the file, the transitions spread over the ranks
// (mpi_verify_distribution); rank 0 reports on all of them. Any error ends
// every rank (they would wait for this one): rank 0 says what it met; a
// worker meets bad input as rank 0 does, so it waits for rank 0 to end the
// run, and says what it met itself only when rank 0 does not.
proofs::VerifyReport verify_on_ranks(const VerifyCliOptions& o, proofs::VerifyOptions& opts) {
  opts.distribution = &mpi_verify_distribution();
  const int rank = farm_rank();
  auto end_all = [&](const char* kind, const char* what, int code) {
    if (mpi_farm().size() == 1) return;  // (one process: main() says it, once)
    if (rank != 0) std::this_thread::sleep_for(std::chrono::seconds(5));
    if (rank == 0) std::fprintf(stderr, "csgen: %s: %s\n", kind, what);
    else std::fprintf(stderr, "csgen: %s (MPI rank %d): %s\n", kind, rank, what);
    std::fflush(stderr);
    abort_farm(code);
  };
  try {
    return proofs::verify_graph_file(o.graph, opts);
  } catch (const InputError& e) {
    end_all("error", e.what(), 2);
    throw;
  } catch (const std::exception& e) {
    end_all("internal error", e.what(), 3);
    throw;
  }
}

int run_verify(const VerifyCliOptions& o) {
  if (o.threads < 1 || o.threads > 256) throw ArgumentError("--threads", "must be between 1 and 256");
  proofs::VerifyOptions opts;
  opts.all = o.all;
  opts.threads = o.threads;
  opts.scene = o.scene;
  const proofs::VerifyReport r = o.mpi ? verify_on_ranks(o, opts) : proofs::verify_graph_file(o.graph, opts);
  if (farm_rank() != 0) return 0;  // (rank 0 reports, and its exit code is the run's)
  if (o.json) {
    nlohmann::json j = {{"ok", r.ok},
                        {"states", r.states},
                        {"transitions", r.transitions},
                        {"segments", r.segments},
                        {"pieces", r.pieces},
                        {"states_failed", r.states_failed},
                        {"transitions_failed", r.transitions_failed},
                        {"seconds", r.seconds},
                        {"format", r.format},
                        {"failures", nlohmann::json::array()}};
    for (const auto& f : r.failures) j["failures"].push_back({{"item", f.item}, {"reason", f.reason}});
    std::cout << j.dump(2) << "\n";
  } else {
    for (const auto& f : r.failures) std::printf("FAILED  %s: %s\n", f.item.c_str(), f.reason.c_str());
    std::printf("%s  %zu states, %zu transitions (%zu segments, %zu pieces) checked in %.2f s",
                r.ok ? "verified" : "REJECTED", r.states, r.transitions, r.segments, r.pieces, r.seconds);
    if (!r.ok) std::printf("; %zu state(s) and %zu transition(s) failed", r.states_failed, r.transitions_failed);
    if (!r.ok && !o.all) std::printf(" (stopped at the first; --all lists every failure)");
    std::printf("\n");
    if (r.format == "csgen-validation/1") {
      const proofs::ValidationCheck& v = r.validation;
      std::printf("          a csgen-validation/1 report: %zu states (%zu confirmed, %zu confirmed elsewhere: certificates checked), "
                  "%zu edges (%zu confirmed: witnesses checked); %zu refutations recomputed, %zu not (pruning rules, crossings, inside A)\n",
                  v.states, v.confirmed_states, v.elsewhere_states, v.edges, v.confirmed_edges, v.refutations_checked,
                  v.refutations_not_checked);
    }
  }
  return r.ok ? 0 : 1;
}

}  // namespace

Runner add_verify(CLI::App& app) {
  auto o = std::make_shared<VerifyCliOptions>();
  app.add_option("graph", o->graph, "graph file (csgen-graph/1) or validation report (csgen-validation/1)")->required();
  app.add_flag("--all", o->all, "check everything and list every failure");
  app.add_option("--threads", o->threads, "worker threads for the transitions (default 1)");
  app.add_flag("--json", o->json, "print the report as JSON");
  app.add_flag("--mpi", o->mpi, "spread the transitions over MPI ranks (csgen-mpi under mpirun; --threads per rank)");
  app.add_option("--scene", o->scene,
                 "your scene file (or 'paper'): the file's embedded scene must equal it exactly (names and units aside)");
  return [o]() { return run_verify(*o); };
}

}  // namespace csgen::cli
