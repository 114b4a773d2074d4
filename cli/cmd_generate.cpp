// csgen generate [SCENE] [-o graph.json] [--float-only] [--threads N] [--auto-seeds]
//                [--graphml FILE] [--dot FILE] [--keep-uncertified] [--seed N] [--quiet]
//                [--representatives N] [--no-reversal] [--max-states N] [--progress]

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "farm.h"
#include "csgen/kernel/input_error.h"
#include "csgen/graph/graph_io.h"

namespace csgen::cli {
namespace {

struct GenerateCliOptions {
  std::string scene;
  std::string output, graphml, dot, log;
  bool float_only = false, auto_seeds = false, keep_uncertified = false, quiet = false, progress = false;
  int threads = 1;
  int representatives = 4;
  std::size_t max_states = GenerateOptions{}.max_states;
  bool no_reversal = false;
  bool mpi = false;
  std::uint64_t seed = 1;
};


int run_generate(const GenerateCliOptions& o, WorkFarm* farm);

// --mpi: every rank runs the same BFS over the farm (csgen-mpi); only rank
// 0 prints and writes. An error that ends one rank but not the others
// (anything but bad input, which every rank meets alike) ends them all.
int run_generate(const GenerateCliOptions& o) {
  if (!o.mpi) return run_generate(o, nullptr);
  WorkFarm& farm = mpi_farm();
  try {
    return run_generate(o, &farm);
  } catch (const InputError&) {
    throw;  // (met before the BFS, and agreed on: see below)
  } catch (const ArgumentError&) {
    throw;
  } catch (const std::exception& e) {
    if (farm.size() > 1) {  // (one process: main() says it, once)
      std::fprintf(stderr, "csgen: internal error (MPI rank %d): %s\n", farm.rank(), e.what());
      abort_farm(3);
    }
    throw;
  }
}

int run_generate(const GenerateCliOptions& o, WorkFarm* farm) {
  const bool owner = !farm || farm->rank() == 0;
  // Bad input ends every rank before the BFS (the ranks agree on it first:
  // only rank 0 writes, so only it checks the outputs).
  std::optional<Scene> loaded;
  std::exception_ptr bad_input;
  try {
    loaded = load_scene(o.scene);
    if (o.threads < 1 || o.threads > 256) throw ArgumentError("--threads", "must be between 1 and 256");
    if (owner) {
      check_writable(o.output, "-o");
      check_writable(o.graphml, "--graphml");
      check_writable(o.dot, "--dot");
      check_writable(o.log, "--log");
    }
  } catch (const InputError&) {
    bad_input = std::current_exception();
  } catch (const ArgumentError&) {
    bad_input = std::current_exception();
  }
  if (farm && !farm->all(!bad_input)) {
    // Rank 0 says what it met; a rank whose input alone was bad (a file
    // another node cannot read) says so itself.
    const bool owner_failed = !farm->all(owner ? !bad_input : true);
    if (owner || !bad_input) {
      if (bad_input) std::rethrow_exception(bad_input);
      return 2;
    }
    if (!owner_failed) {
      try {
        std::rethrow_exception(bad_input);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "csgen: error (MPI rank %d): %s\n", farm->rank(), e.what());
      }
    }
    return 2;
  }
  if (bad_input) std::rethrow_exception(bad_input);
  const Scene& scene = *loaded;
  GenerateOptions go;
  go.certify = !o.float_only;
  go.threads = o.threads;
  go.auto_seeds = o.auto_seeds;
  go.keep_uncertified = o.keep_uncertified;
  go.seed = o.seed;
  if (o.representatives < 1 || o.representatives > 64) throw ArgumentError("--representatives", "must be between 1 and 64");
  go.max_representatives = o.representatives;
  if (o.max_states < 1) throw ArgumentError("--max-states", "must be at least 1");
  go.max_states = o.max_states;
  go.reverse_arrivals = !o.no_reversal;
  go.compact_witnesses = true;  // the command only writes the witnesses: about half the peak memory
  go.farm = farm;
  // Progress after each BFS round: on a terminal one line rewritten in
  // place; elsewhere (a log file, a batch job) a line of its own, after
  // every round with --progress, else once a run has taken 10 s and then at
  // most every 10 s (so that short runs print nothing but their summary).
  const bool tty = owner && isatty(STDERR_FILENO) && !o.quiet;
  auto progress_text = [](const GenerateProgress& p) {
    char line[160];
    std::snprintf(line, sizeof line, "states %zu, frontier %zu, hypotheses checked %zu (%.0f/s)", p.states, p.frontier,
                  p.hypotheses_checked, p.seconds > 0 ? double(p.hypotheses_checked) / p.seconds : 0.0);
    return std::string(line);
  };
  if (tty && !o.progress) {
    go.progress = [progress_text](const GenerateProgress& p) {
      std::fprintf(stderr, "\r  %s   ", progress_text(p).c_str());
      std::fflush(stderr);
    };
  } else if (owner && !o.quiet) {
    go.progress = [progress_text, every = o.progress, last = -1.0](const GenerateProgress& p) mutable {
      if (!every && (p.seconds < 10 || (last >= 0 && p.seconds - last < 10))) return;
      last = p.seconds;
      std::fprintf(stderr, "csgen: %.1f s: %s\n", p.seconds, progress_text(p).c_str());
      std::fflush(stderr);
    };
  }
  std::string log;
  if (!o.log.empty()) {
    go.on_outcome = [&log](const ContactState& from, const ContactFormation& to, const TransitionOutcome& t) {
      log += to_string(from.cf) + " -> " + to_string(to) + ": " + to_string(t.status) + ": " + t.reason + "\n";
    };
  }
  ContactStateGraph g = generate_graph(scene, go);
  if (!owner) return 0;  // (rank 0 has the graph with its witnesses)
  if (tty && !o.progress) std::fprintf(stderr, "\r%80s\r", "");
  // A seed that cannot be certified: a warning when others made states, and
  // bad input (nothing written) when no state came of any seed.
  const std::string file = o.scene.empty() ? "paper" : o.scene;
  for (const auto& seed : g.stats.seeds) {
    if (seed.certified || seed.automatic) continue;
    const std::string what = seed.place + " " + seed.cf + ": not certified: " + seed.reason;
    if (g.states.empty())
      throw InputError(file, seed.place, seed.cf + " is not certified: " + seed.reason + " (give a guess, or check that the CF is realizable)");
    std::fprintf(stderr, "csgen: warning: %s: %s\n", file.c_str(), what.c_str());
  }
  if (g.states.empty()) throw InputError(file, "seeds", "no seed to start from (add seeds, or --auto-seeds)");
  if (!o.log.empty()) write_text_file(o.log, log);
  if (!o.output.empty()) write_graph_file(o.output, g, o.threads);
  if (!o.graphml.empty()) write_text_file(o.graphml, graph_to_graphml(g));
  if (!o.dot.empty()) write_text_file(o.dot, graph_to_dot(g));
  if (!o.quiet) {
    std::cout << summary_table(g);
    if (!o.output.empty()) std::cout << "  graph file                         " << o.output << "\n";
  }
  return 0;
}

}  // namespace

Runner add_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateCliOptions>();
  app.add_option("scene", o->scene, "scene file (JSON); default: the built-in paper example");
  app.add_option("-o,--output", o->output, "write the graph file (csgen-graph/1, every certificate included; zstd-compressed when the name ends in .zst)");
  app.add_option("--graphml", o->graphml, "also write GraphML (NetworkX, yEd, Gephi)");
  app.add_option("--dot", o->dot, "also write Graphviz DOT");
  app.add_flag("--float-only", o->float_only, "the same search with numeric checks only: no certificates");
  app.add_option("--threads", o->threads, "worker threads for the hypotheses of a state (default 1)");
  app.add_flag("--auto-seeds", o->auto_seeds, "also seed from every realizable CF of the highest cardinality found");
  app.add_option("--log", o->log, "write one line per hypothesis checked: its outcome and why");
  app.add_flag("--keep-uncertified", o->keep_uncertified, "keep transitions found numerically but not certified (marked)");
  app.add_option("--seed", o->seed, "random seed of the searches (deterministic)");
  app.add_option("--representatives", o->representatives,
                 "certified configurations kept per state, each tried again where the others failed (default 4; 1: the paper's one per state)");
  app.add_option("--max-states", o->max_states,
                 "stop adding states at N (default 100000); the summary says INCOMPLETE and how many motions were left out");
  app.add_flag("--no-reversal", o->no_reversal, "do not try failed arrivals as the opposite departure run backwards");
  app.add_flag("-q,--quiet", o->quiet, "print nothing");
  app.add_flag("--progress", o->progress,
               "a progress line of its own on stderr after every BFS round (without it: rewritten in place on a terminal; "
               "elsewhere once a run passes 10 s, then every 10 s or more)");
  app.add_flag("--mpi", o->mpi,
               "spread the hypotheses over MPI ranks (csgen-mpi under mpirun; --threads per rank): the same graph file");
  return [o] { return run_generate(*o); };
}

}  // namespace csgen::cli
