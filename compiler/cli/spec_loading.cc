#include "compiler/cli/spec_loading.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "compiler/spec/parse_spec.h"

namespace qlcc::cli {

namespace {

// The file's bytes, or nullopt with a diagnostic.
std::optional<std::string> ReadSpecFile(const std::string& path, Diagnostics& diagnostics) {
  const char* example = "give the path of a JSON spec, e.g. examples/maglev/maglev.json";
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    diagnostics.Error("", "file", "cannot read the spec: no such file", example);
    return std::nullopt;
  }
  if (std::filesystem::is_directory(status)) {
    diagnostics.Error("", "file", "cannot read the spec: it is a directory, not a file", example);
    return std::nullopt;
  }
  // Refused before reading: a spec is a few kilobytes, and a 100 MB file took
  // seconds to parse before any diagnostic.
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxSpecFileBytes) {
    diagnostics.Error("", "file",
                      fmt::format("cannot read the spec: it is {} bytes, the largest spec qlcc reads is "
                                  "{} bytes (16 MiB)",
                                  bytes, kMaxSpecFileBytes),
                      "a spec is a small JSON object; check that SPEC is the right file");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diagnostics.Error("", "file", std::string("cannot read the spec: ") + std::strerror(errno));
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    diagnostics.Error("", "file", "cannot read the spec: read error");
    return std::nullopt;
  }
  return text.str();
}

}  // namespace

LoadedProblem LoadProblem(const std::string& path) {
  LoadedProblem loaded;
  loaded.exit_code = kExitInvalid;
  std::optional<std::string> text = ReadSpecFile(path, loaded.diagnostics);
  if (!text) return loaded;
  loaded.text = *text;
  ParseResult parsed = ParseSpec(*text);
  loaded.diagnostics.Append(parsed.diagnostics);
  if (!parsed.spec) return loaded;
  LowerResult lowered = Lower(*parsed.spec);
  loaded.diagnostics.Append(lowered.diagnostics);
  if (!lowered.problem) return loaded;
  loaded.problem = std::move(lowered.problem);
  loaded.exit_code = kExitOk;
  return loaded;
}

void PrintDiagnostics(const std::string& path, const Diagnostics& diagnostics, std::ostream& err) {
  err << Render(path, diagnostics);
}

}  // namespace qlcc::cli
