// Fuzz target `verify`: the independent checker on a graph file or a
// validation report (proofs::verify_graph_file, what `csgen verify` runs).
// The checker reads a path, so each input is written to one temporary file
// (per process) first; the checker's file is not changed here.
//
// Normal answers: InputError (the file cannot be read: exit 2), and a report
// with ok true (exit 0) or false with failures naming why (exit 1). A
// report that is not ok must name a failure.

#include <unistd.h>

#include <cstdio>
#include <string>

#include "csgen/proofs/verify.h"
#include "fuzz_support.h"

namespace {

const std::string& temp_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/csgen-fuzz-verify-" + std::to_string(getpid()) + ".json";
  }();
  return path;
}

struct RemoveAtExit {
  ~RemoveAtExit() { std::remove(temp_path().c_str()); }
} remove_at_exit;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::FILE* f = std::fopen(temp_path().c_str(), "wb");
    if (!f) csgen_fuzz::finding("cannot write " + temp_path());
    if (size > 0 && std::fwrite(data, 1, size, f) != size) csgen_fuzz::finding("cannot write " + temp_path());
    std::fclose(f);
  }
  csgen_fuzz::expect_input_errors_only([&] {
    csgen::proofs::VerifyOptions options;
    options.all = true;  // every item checked, not only up to the first failure
    options.threads = 1;
    const csgen::proofs::VerifyReport r = csgen::proofs::verify_graph_file(temp_path(), options);
    if (!r.ok && r.failures.empty()) csgen_fuzz::finding("a rejected file without a failure named");
    for (const auto& failure : r.failures) {
      if (failure.reason.empty()) csgen_fuzz::finding("a failure without a reason: " + failure.item);
    }
  });
  return 0;
}
