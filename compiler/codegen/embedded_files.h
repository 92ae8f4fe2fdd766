#pragma once
// The codegen templates and runtime headers, embedded into the library at
// build time (embed_files.cmake): an installed qlcc needs no data folder, and
// renders exactly the templates it was tested with. For template development
// CodegenOptions::template_dir reads them from a folder instead.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace qlcc::codegen {

struct EmbeddedFile {
  const char* name;           // file name, e.g. "statespace_float.c.mustache"
  const unsigned char* data;  // size bytes (plus a trailing NUL)
  size_t size;
};

namespace internal {
extern const EmbeddedFile kEmbeddedFiles[];
extern const int kEmbeddedFileCount;
}  // namespace internal

// The embedded file of that name, or nullopt.
std::optional<std::string> FindEmbeddedFile(const std::string& name);
std::vector<std::string> EmbeddedFileNames();

// From `directory` when not empty (a file missing there is nullopt), else embedded.
std::optional<std::string> LoadCodegenFile(const std::string& name, const std::string& directory);

}  // namespace qlcc::codegen
