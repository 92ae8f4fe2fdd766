// ReplaceFolder, CheckReplaceable and CleanStaleFolders (compiler/cli/
// output_folder.h) on a real file system, in a fresh folder per test.
#include "compiler/cli/output_folder.h"

#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace qlcc::cli {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(OUTPUT_FOLDER_WORK_DIR) / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void Write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
  // Sibling names of `root_` other than the ones given.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(root_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  // A pid that belongs to no process: a child that has exited and been reaped.
  static long DeadPid() {
    const pid_t pid = fork();
    if (pid == 0) _exit(0);
    int status = 0;
    waitpid(pid, &status, 0);
    return static_cast<long>(pid);
  }
  fs::path root_;
};

TEST_F(OutputFolderTest, CreatesAFolderThatDidNotExist) {
  const fs::path dir = root_ / "nested" / "out";
  const FolderWrite w = ReplaceFolder(dir, {{"report.json", "{}\n"}, {"a.c", "int a;\n"}});
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_FALSE(w.exchanged);
  EXPECT_EQ(Read(dir / "a.c"), "int a;\n");
  EXPECT_EQ(Read(dir / "report.json"), "{}\n");
  EXPECT_EQ(Entries(), std::vector<std::string>{"nested"});
}

TEST_F(OutputFolderTest, ExchangeReplacesTheWholeFolder) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "old"}, {"old.c", "old"}}).ok);
  const FolderWrite w = ReplaceFolder(dir, {{"report.json", "new"}, {"new.c", "new"}});
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_TRUE(w.exchanged);  // Linux, a local file system
  EXPECT_EQ(Read(dir / "report.json"), "new");
  EXPECT_TRUE(fs::exists(dir / "new.c"));
  EXPECT_FALSE(fs::exists(dir / "old.c"));  // replaced whole, not merged
  EXPECT_EQ(Entries(), std::vector<std::string>{"out"});  // no temporary or old folder left
}

TEST_F(OutputFolderTest, FallbackWithoutExchangeGivesTheSameResult) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "old"}, {"old.c", "old"}}).ok);
  const FolderWrite w = ReplaceFolder(dir, {{"report.json", "new"}}, {.use_exchange = false});
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_FALSE(w.exchanged);
  EXPECT_EQ(Read(dir / "report.json"), "new");
  EXPECT_FALSE(fs::exists(dir / "old.c"));
  EXPECT_EQ(Entries(), std::vector<std::string>{"out"});
}

TEST_F(OutputFolderTest, RefusesFoldersQlccDidNotWrite) {
  const fs::path mine = root_ / "mine";
  fs::create_directories(mine);
  Write(mine / "thesis.tex", "precious");
  EXPECT_NE(CheckReplaceable(mine), "");
  const FolderWrite w = ReplaceFolder(mine, {{"report.json", "{}"}});
  EXPECT_FALSE(w.ok);
  EXPECT_NE(w.error.find("will not replace"), std::string::npos) << w.error;
  EXPECT_EQ(Read(mine / "thesis.tex"), "precious");
  Write(root_ / "file", "x");
  EXPECT_NE(CheckReplaceable(root_ / "file"), "");
  fs::create_directories(root_ / "empty");
  EXPECT_EQ(CheckReplaceable(root_ / "empty"), "");
  EXPECT_EQ(CheckReplaceable(root_ / "absent"), "");
  EXPECT_FALSE(ReplaceFolder(root_ / ".", {{"report.json", "{}"}}).ok);
  EXPECT_FALSE(RemoveOutputFolder(mine));
  EXPECT_TRUE(fs::exists(mine / "thesis.tex"));
}

TEST_F(OutputFolderTest, BadFileNameLeavesNothingBehind) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "old"}}).ok);
  const FolderWrite w = ReplaceFolder(dir, {{"report.json", "new"}, {"../escape", "x"}});
  EXPECT_FALSE(w.ok);
  EXPECT_EQ(Read(dir / "report.json"), "old");
  EXPECT_FALSE(fs::exists(root_ / "escape"));
  EXPECT_EQ(Entries(), std::vector<std::string>{"out"});
}

TEST_F(OutputFolderTest, CleansOnlyTheLeftoversOfDeadProcesses) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "good"}}).ok);
  const std::string dead = std::to_string(DeadPid());
  const std::string live = std::to_string(static_cast<long>(getppid()));  // alive: our parent
  for (const std::string& name : {"out.tmp-" + dead, "out.failed.tmp-" + dead, "out.tmp-" + live,
                                  "other.tmp-" + dead, "out.tmp-x" + dead}) {
    fs::create_directories(root_ / name);
  }
  // An orphan of the fallback's window, with DIR present: removed.
  fs::create_directories(root_ / ("out.old-" + dead));
  const std::vector<std::string> cleaned = CleanStaleFolders(dir);
  EXPECT_EQ(cleaned.size(), 3u);
  EXPECT_EQ(Entries(), (std::vector<std::string>{"other.tmp-" + dead, "out", "out.tmp-" + live,
                                                 "out.tmp-x" + dead}));
  EXPECT_EQ(Read(dir / "report.json"), "good");
}

TEST_F(OutputFolderTest, RestoresTheOldOutputOrphanedInTheFallbackWindow) {
  // A crash between the fallback's two renames: DIR missing, the old output
  // at DIR.old-<pid>, the new one at DIR.tmp-<pid>.
  const std::string dead = std::to_string(DeadPid());
  fs::create_directories(root_ / ("out.old-" + dead));
  Write(root_ / ("out.old-" + dead) / "report.json", "old");
  fs::create_directories(root_ / ("out.tmp-" + dead));
  Write(root_ / ("out.tmp-" + dead) / "report.json", "new, never confirmed");
  CleanStaleFolders(root_ / "out");
  EXPECT_EQ(Entries(), std::vector<std::string>{"out"});
  EXPECT_EQ(Read(root_ / "out" / "report.json"), "old");
}

}  // namespace
}  // namespace qlcc::cli
