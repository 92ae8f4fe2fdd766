#include "compiler/codegen/embedded_files.h"

#include <fstream>
#include <sstream>

namespace qlcc::codegen {

std::optional<std::string> FindEmbeddedFile(const std::string& name) {
  for (int i = 0; i < internal::kEmbeddedFileCount; ++i) {
    const EmbeddedFile& f = internal::kEmbeddedFiles[i];
    if (name == f.name) return std::string(reinterpret_cast<const char*>(f.data), f.size);
  }
  return std::nullopt;
}

std::vector<std::string> EmbeddedFileNames() {
  std::vector<std::string> names;
  for (int i = 0; i < internal::kEmbeddedFileCount; ++i) names.emplace_back(internal::kEmbeddedFiles[i].name);
  return names;
}

std::optional<std::string> LoadCodegenFile(const std::string& name, const std::string& directory) {
  if (directory.empty()) return FindEmbeddedFile(name);
  std::ifstream in(directory + "/" + name, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace qlcc::codegen
