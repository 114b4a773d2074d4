// Fuzz target `scene`: scene text -> Scene with full validation, through the
// facade (csgen::scene_from_text: the JSON reader, the scene's checks, and
// its seeds' CFs checked against it), as every command reads a scene file.
//
// Checks, beyond "no crash, no leak, no hang, only InputError": an accepted
// scene written back in scene-file form (scene_to_json) reads back to the
// same scene-file form (exact numbers, no epsilon).

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "csgen/csgen.h"
#include "csgen/kernel/scene_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = csgen_fuzz::as_text(data, size);
  std::optional<csgen::Scene> scene;
  csgen_fuzz::expect_input_errors_only([&] { scene = csgen::scene_from_text(text, "fuzz.json"); });
  if (!scene) return 0;
  const nlohmann::json written = csgen::scene_to_json(*scene);
  const std::string again_text = written.dump();
  std::optional<csgen::Scene> again;
  try {
    again.emplace(csgen::scene_from_text(again_text, "written.json"));
  } catch (const csgen::InputError& e) {
    csgen_fuzz::finding(std::string("an accepted scene, written back, is rejected: ") + e.what() + "\n" + again_text);
  }
  if (csgen::scene_to_json(*again) != written) {
    csgen_fuzz::finding("an accepted scene does not read back equal:\n" + again_text + "\n" +
                        csgen::scene_to_json(*again).dump());
  }
  return 0;
}
