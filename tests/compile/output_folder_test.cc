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
  ReplaceFolderOptions no_exchange;
  no_exchange.use_exchange = false;
  const FolderWrite w = ReplaceFolder(dir, {{"report.json", "new"}}, no_exchange);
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

// A file saved into DIR while the compile ran (after the first ownership
// check, before the exchange): the old folder is put back, nothing replaced,
// and the file kept -- with the exchange and with the fallback's renames.
TEST_F(OutputFolderTest, AFileSavedIntoDirDuringTheWriteKeepsTheOldFolder) {
  for (const bool exchange : {true, false}) {
    const fs::path dir = root_ / (exchange ? "out_exchange" : "out_rename");
    ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "old"}}).ok);
    ReplaceFolderOptions options;
    options.use_exchange = exchange;
    options.after_write = [&] { Write(dir / "notes.txt", "saved meanwhile"); };
    const FolderWrite w = ReplaceFolder(dir, {{"report.json", "new"}}, options);
    EXPECT_FALSE(w.ok);
    EXPECT_NE(w.error.find("changed during the compile"), std::string::npos) << w.error;
    EXPECT_EQ(Read(dir / "report.json"), "old");
    EXPECT_EQ(Read(dir / "notes.txt"), "saved meanwhile");
  }
  // No temporary or old folder left beside them.
  EXPECT_EQ(Entries(), (std::vector<std::string>{"out_exchange", "out_rename"}));
}

TEST_F(OutputFolderTest, WritesAManifestThatListsEveryFile) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "{}"}, {"a.c", "int a;"}}).ok);
  EXPECT_EQ(Read(dir / kManifestName), "qlcc output folder 1\n.qlcc-output\na.c\nreport.json\n");
}

TEST_F(OutputFolderTest, RefusesAnOwnedFolderThatAlsoHoldsTheUsersFiles) {
  // A report.json (or even a manifest) among the user's own files does not
  // make the folder qlcc's: only what the manifest lists may be replaced.
  const fs::path docs = root_ / "docs";
  ASSERT_TRUE(ReplaceFolder(docs, {{"report.json", "{}"}}).ok);
  Write(docs / "thesis.tex", "precious");
  fs::create_directories(docs / "figures");
  const std::string why = CheckReplaceable(docs);
  EXPECT_NE(why.find("figures, thesis.tex"), std::string::npos) << why;
  EXPECT_FALSE(ReplaceFolder(docs, {{"report.json", "new"}}).ok);
  EXPECT_FALSE(RemoveOutputFolder(docs));
  EXPECT_EQ(Read(docs / "thesis.tex"), "precious");
  EXPECT_EQ(Read(docs / "report.json"), "{}");
  // A folder with a report.json and no manifest is not qlcc's either.
  const fs::path legacy = root_ / "legacy";
  fs::create_directories(legacy);
  Write(legacy / "report.json", "{}");
  EXPECT_NE(CheckReplaceable(legacy), "");
  // Nor is one whose manifest has another format line.
  const fs::path forged = root_ / "forged";
  fs::create_directories(forged);
  Write(forged / kManifestName, "qlcc output folder 99\n.qlcc-output\n");
  EXPECT_NE(CheckReplaceable(forged), "");
}

TEST_F(OutputFolderTest, InputsInsideTheOutputFolderAreRefused) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "{}"}}).ok);
  fs::create_directories(root_ / "out2");
  for (const fs::path& p : {dir / "spec.json", root_ / "out2" / "spec.json", root_ / "spec.json"}) Write(p, "{}");
  EXPECT_NE(CheckOutsideOutput(dir / "spec.json", dir), "");
  EXPECT_NE(CheckOutsideOutput(root_ / "out" / "." / "spec.json", root_ / "out/"), "");
  EXPECT_NE(CheckOutsideOutput(root_ / "out2" / ".." / "out" / "spec.json", dir), "");
  // Through links: a link outside that points in, and a linked folder.
  fs::create_symlink(dir / "spec.json", root_ / "link.json");
  fs::create_directory_symlink(dir, root_ / "alias");
  EXPECT_NE(CheckOutsideOutput(root_ / "link.json", dir), "");
  EXPECT_NE(CheckOutsideOutput(root_ / "alias" / "spec.json", dir), "");
  // Outside: a sibling with a longer name, the parent, a pipe.
  EXPECT_EQ(CheckOutsideOutput(root_ / "out2" / "spec.json", dir), "");
  EXPECT_EQ(CheckOutsideOutput(root_ / "spec.json", dir), "");
  EXPECT_EQ(CheckOutsideOutput("/dev/stdin", dir), "");
}

TEST_F(OutputFolderTest, OutputFolderNamesAreNormalized) {
  EXPECT_EQ(ResolveOutputFolder("newdir/").failed, fs::path("newdir.failed"));
  EXPECT_EQ(ResolveOutputFolder("a/./b").dir, fs::path("a/b"));
  for (const std::string bad : {".", "./", "..", "a/..", "/", ""}) EXPECT_NE(ResolveOutputFolder(bad).error, "") << bad;
}

TEST_F(OutputFolderTest, CleansOnlyTheLeftoversOfDeadProcesses) {
  const fs::path dir = root_ / "out";
  ASSERT_TRUE(ReplaceFolder(dir, {{"report.json", "good"}}).ok);
  const std::string dead_pid = std::to_string(DeadPid());
  const std::string dead = dead_pid + "-0123456789abcdef";
  const std::string live = std::to_string(static_cast<long>(getppid())) + "-0123456789abcdef";  // our parent
  // qlcc's own leftovers: an owned folder (a manifest and what it lists) or
  // an empty one, of a dead process.
  const std::vector<std::string> ours = {"out.qlcc-tmp-" + dead, "out.failed.qlcc-tmp-" + dead};
  for (const std::string& name : ours) {
    fs::create_directories(root_ / name);
  }
  Write(root_ / ours[0] / kManifestName, "qlcc output folder 1\n.qlcc-output\nreport.json\n");
  Write(root_ / ours[0] / "report.json", "partial");
  // Not qlcc's, or not provably so: every one is kept.
  const std::vector<std::string> kept = {
      "out.qlcc-tmp-" + live,                            // a live process's
      "other.qlcc-tmp-" + dead,                          // another folder's
      "out.qlcc-tmp-" + dead + "0",                      // not the exact form
      "out.qlcc-tmp-" + dead_pid + "-0123456789ABCDEF",  // upper-case digits: not ours
      "out.qlcc-tmp-0" + dead,                           // a leading zero: not a pid as printed
      "out.tmp-99999999",
      "out.old-20231216",  // the user's own names
  };
  for (const std::string& name : kept) fs::create_directories(root_ / name);
  // Exactly our form, a dead process, but no manifest: the user's.
  const std::string unowned = "out.qlcc-tmp-" + std::to_string(DeadPid()) + "-fedcba9876543210";
  fs::create_directories(root_ / unowned);
  Write(root_ / unowned / "notes.txt", "mine");
  // A killed run's temporary whose manifest was cut short: ours, cleaned.
  const std::string cut = "out.qlcc-tmp-" + std::to_string(DeadPid()) + "-00000000000000aa";
  fs::create_directories(root_ / cut);
  Write(root_ / cut / kManifestName, "qlcc outp");
  // Named like ours, but holding a file the manifest does not list.
  const std::string foreign = "out.failed.qlcc-old-" + dead;
  fs::create_directories(root_ / foreign);
  Write(root_ / foreign / "notes.txt", "mine");
  // A regular file with a temporary's name.
  Write(root_ / ("out.qlcc-old-" + dead), "a file");
  const std::vector<std::string> cleaned = CleanStaleFolders(dir);
  EXPECT_EQ(cleaned.size(), 3u);
  std::vector<std::string> expected = kept;
  expected.push_back("out");
  expected.push_back(unowned);
  expected.push_back(foreign);
  expected.push_back("out.qlcc-old-" + dead);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(Entries(), expected);
  EXPECT_EQ(Read(dir / "report.json"), "good");
  EXPECT_EQ(Read(root_ / foreign / "notes.txt"), "mine");
}

TEST_F(OutputFolderTest, RestoresTheOldOutputOrphanedInTheFallbackWindow) {
  // A crash between the fallback's two renames: DIR missing, the old output
  // under the old name, the new one under the temporary name.
  const std::string dead = std::to_string(DeadPid()) + "-00000000deadbeef";
  const fs::path built = root_ / "built";
  ASSERT_TRUE(ReplaceFolder(built, {{"report.json", "old"}}).ok);
  fs::rename(built, root_ / ("out.qlcc-old-" + dead));
  ASSERT_TRUE(ReplaceFolder(built, {{"report.json", "new, never confirmed"}}).ok);
  fs::rename(built, root_ / ("out.qlcc-tmp-" + dead));
  CleanStaleFolders(root_ / "out");
  EXPECT_EQ(Entries(), std::vector<std::string>{"out"});
  EXPECT_EQ(Read(root_ / "out" / "report.json"), "old");
}

}  // namespace
}  // namespace qlcc::cli
