// csgen: certified contact state graphs between a polygon and a planar chain.
//
// Exit codes (DESIGN §6): 0 success, 1 a refutation (verify, validate), 2 bad input
// (file or argument), printed as one line naming the place, 3 an internal
// error or an exhausted resource (never 0, 1 or 2: a crash of the checker
// must not read as a refutation).

#include <CLI/CLI.hpp>
#include <gmp.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>

#include "commands.h"
#include "farm.h"
#include "csgen/kernel/input_error.h"

namespace {

// GMP (and MPFR, MPFI on top of it) abort when an allocation fails, which
// would read as a crash (exit 134). Its manual allows allocation functions
// only to end the program, not to throw: so end it the way DESIGN §6 says,
// one line and exit 3. (Output files are written to a temporary name and
// renamed when complete, so none is left half-written.)
[[noreturn]] void out_of_memory() {
  static const char message[] = "csgen: internal error: out of memory\n";
  [[maybe_unused]] ssize_t written = write(STDERR_FILENO, message, sizeof message - 1);
  _exit(3);
}
void* gmp_allocate(std::size_t size) {
  void* p = std::malloc(size);
  if (!p) out_of_memory();
  return p;
}
void* gmp_reallocate(void* old, std::size_t, std::size_t size) {
  void* p = std::realloc(old, size);
  if (!p) out_of_memory();
  return p;
}
void gmp_free(void* p, std::size_t) { std::free(p); }

}  // namespace

int main(int argc, char** argv) {
  using namespace csgen;
  mp_set_memory_functions(gmp_allocate, gmp_reallocate, gmp_free);
  CLI::App app{"csgen - certified contact state graphs between a polygon and a planar kinematic chain"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "csgen 0.1.0");
  std::vector<std::pair<CLI::App*, cli::Runner>> commands;
  auto add = [&](cli::Runner (*adder)(CLI::App&), const char* name, const char* help) {
    CLI::App* sub = app.add_subcommand(name, help);
    commands.emplace_back(sub, adder(*sub));
  };
  add(cli::add_generate, "generate", "the LN contact state graph by BFS from the seeds, every state and transition certified");
  add(cli::add_verify, "verify", "independently re-check every certificate of a graph file");
  add(cli::add_validate, "validate", "cross-check another tool's floating-point contact graph, item by item");
  add(cli::add_classify, "classify", "exact CF, joint states and labels of one configuration");
  add(cli::add_hypothesize, "hypothesize", "hypothesised LN CFs of a CF after the ten pruning rules");
  add(cli::add_certify, "certify", "certify a contact state: an exact configuration or a Krawczyk box");
  add(cli::add_transition, "transition", "search and certify a neighbouring transition motion");
  add(cli::add_render, "render", "SVG pictures: a configuration, a state, a witness path, the graph");
  add(cli::add_report, "report", "one self-contained HTML page with every state and transition of a graph file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "csgen: error: " << e.what() << " (see csgen --help)\n";
    return 2;
  }
  try {
    for (auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
  } catch (const InputError& e) {
    if (cli::farm_rank() == 0) std::cerr << "csgen: error: " << e.what() << "\n";  // (every MPI rank meets it)
    return 2;
  } catch (const cli::ArgumentError& e) {
    if (cli::farm_rank() == 0) std::cerr << "csgen: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "csgen: internal error: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "csgen: internal error: " << e.what() << "\n";
    return 3;
  } catch (...) {
    std::cerr << "csgen: internal error: an unknown exception\n";
    return 3;
  }
  return 0;
}
