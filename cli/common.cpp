#include "commands.h"

#include "csgen/kernel/scene_io.h"

namespace csgen::cli {

Scene load_scene(const std::string& path) {
  if (path.empty() || path == "paper") return builtin_paper_scene();
  return read_scene_file(path);
}

}  // namespace csgen::cli
