#include "commands.h"

#include <cstdio>
#include <fstream>

namespace csgen::cli {

void check_writable(const std::string& path, const char* option) {
  if (path.empty()) return;
  const std::string probe = path + ".tmp-csgen";
  std::ofstream out(probe);
  if (!out) throw ArgumentError(option, path + ": cannot write file");
  out.close();
  std::remove(probe.c_str());
}

}  // namespace csgen::cli
