#pragma once
// Shared by the fuzz targets (fuzz/README.md): what a target may treat as a
// normal answer, and how it reports a finding.
//
// A target calls csgen's reader on the input. csgen::InputError is the
// documented answer to bad input and is swallowed; every other exception is
// left to escape, so that libFuzzer (or the replay executable) reports it
// as a crash (std::terminate -> abort). A broken invariant (a round trip
// that does not read back equal) is reported by finding(), which aborts.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "csgen/kernel/input_error.h"

namespace csgen_fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "csgen fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

// Runs f(); an InputError is a normal answer (its message must be one line
// that is not empty: DESIGN §6).
template <class F>
void expect_input_errors_only(F&& f) {
  try {
    f();
  } catch (const csgen::InputError& e) {
    const std::string m = e.what();
    if (m.empty()) finding("an InputError with an empty message");
    if (m.find('\n') != std::string::npos) finding("an InputError message of more than one line: " + m);
  }
}

}  // namespace csgen_fuzz
