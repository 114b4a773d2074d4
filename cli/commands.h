#pragma once
// The csgen subcommands. Each registers its options on a CLI11 subcommand and
// returns the function that runs it (exit code 0, or throws on bad input).

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "csgen/csgen.h"

namespace csgen::cli {

using Runner = std::function<int()>;

Runner add_classify(CLI::App& app);
Runner add_hypothesize(CLI::App& app);
Runner add_certify(CLI::App& app);
Runner add_transition(CLI::App& app);
Runner add_generate(CLI::App& app);
Runner add_verify(CLI::App& app);
Runner add_render(CLI::App& app);
Runner add_report(CLI::App& app);
Runner add_validate(CLI::App& app);

// Thrown for a bad command-line argument; printed as one line, exit code 2.
struct ArgumentError : std::runtime_error {
  ArgumentError(const std::string& option, const std::string& problem) : std::runtime_error(option + ": " + problem) {}
};

// Fails early (before a long run) when an output file cannot be written
// (ArgumentError naming the option).
void check_writable(const std::string& path, const char* option);

}  // namespace csgen::cli
