#pragma once
// Golden-file comparison for generated code: QLCC_REBASE=1 rewrites the
// expected files; a mismatch fails with a unified diff (diff -u).
// The C, its header, CMakeLists.txt and README.md are golden; the runtime
// header qlcc_fixed.h is compared with runtime/ (it is copied as it is), and
// codegen-model.json, what the C was rendered from, is left out (the C is
// the golden form of the same content).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace qlcc::codegen::testing {

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::string UnifiedDiff(const std::filesystem::path& expected, const std::string& actual) {
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("qlcc_golden_actual_" + std::to_string(std::rand()));
  WriteFile(tmp, actual);
  std::string cmd = "diff -u '" + expected.string() + "' '" + tmp.string() + "' 2>&1";
  std::string out;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
    pclose(pipe);
  }
  std::filesystem::remove(tmp);
  return out.size() > 20000 ? out.substr(0, 20000) + "\n...(diff cut)" : out;
}

// "" when every file matches (or was rebased), else the diffs.
inline std::string CompareGolden(const std::filesystem::path& dir,
                                 const std::map<std::string, std::string>& generated) {
  const bool rebase = std::getenv("QLCC_REBASE") && std::string(std::getenv("QLCC_REBASE")) == "1";
  std::string problems;
  std::map<std::string, std::string> files;
  for (const auto& [name, text] : generated) {
    if (name == "codegen-model.json") continue;
    if (name == "qlcc_fixed.h") {
      if (text != ReadFile(std::filesystem::path(QLCC_SOURCE_DIR) / "runtime" / name))
        problems += "qlcc_fixed.h differs from runtime/qlcc_fixed.h\n";
      continue;
    }
    files[name] = text;
  }
  if (rebase) {
    std::filesystem::remove_all(dir);
    for (const auto& [name, text] : files) WriteFile(dir / name, text);
    return problems;
  }
  for (const auto& [name, text] : files) {
    const auto path = dir / name;
    if (!std::filesystem::exists(path)) {
      problems += "missing golden file " + path.string() + " (run with QLCC_REBASE=1)\n";
    } else if (ReadFile(path) != text) {
      problems += UnifiedDiff(path, text);
    }
  }
  if (std::filesystem::exists(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (!files.count(entry.path().filename().string())) {
        problems += "golden file no longer generated: " + entry.path().string() + "\n";
      }
    }
  }
  return problems;
}

}  // namespace qlcc::codegen::testing
