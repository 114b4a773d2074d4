#include "commands.h"

#include <cstdio>
#include <fstream>

#include "csgen/kernel/scene_io.h"

namespace csgen::cli {

Scene load_scene(const std::string& path) {
  if (path.empty() || path == "paper") return builtin_paper_scene();
  return read_scene_file(path);
}

void check_writable(const std::string& path, const char* option) {
  if (path.empty()) return;
  const std::string probe = path + ".tmp-csgen";
  std::ofstream out(probe);
  if (!out) throw ArgumentError(option, path + ": cannot write file");
  out.close();
  std::remove(probe.c_str());
}

}  // namespace csgen::cli
