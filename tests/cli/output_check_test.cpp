// Every file a command writes is checked before the work starts: a missing folder, a folder named
// like the file, a path under a regular file, /proc, /sys and (for users other than root) a
// read-only folder fail at once with exit code 3, the reason (strerror) and no file left behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;
using obscura::testing::CommandResult;
using obscura::testing::run_obscura;

namespace {

class OutputCheck : public obscura::testing::ScratchDirTest {
 public:
  OutputCheck() : ScratchDirTest("output_check") {}
  using ScratchDirTest::dir_;  // the cases below build their paths from it
  using ScratchDirTest::path;
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(path("file.txt")) << "a regular file";
    fs::create_directories(path("folder.png"));
    fs::create_directories(path("folder.csv"));
    fs::create_directories(path("folder.json"));
    fs::create_directories(path("folder.ckpt"));
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    ScratchDirTest::TearDown();
  }
  // Everything in the test folder except what SetUp made.
  std::vector<std::string> stray_files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string name = fs::relative(e.path(), dir_).string();
      if (name != "file.txt" && !name.starts_with("folder.")) out.push_back(name);
    }
    return out;
  }
};

struct BadPath {
  std::string name;    // what the case is
  std::string file;    // the output path, with EXT for the extension
  std::string reason;  // strerror's text
};

// Locations that fail for root as for anyone. "EXT" is replaced by the output's extension.
std::vector<BadPath> bad_paths(const OutputCheck& t, const std::string& folder_named_like_file) {
  std::vector<BadPath> cases = {
      {"missing folder", t.dir_.string() + "/no/such/dir/out.EXT", "No such file or directory"},
      {"under a regular file", t.dir_.string() + "/file.txt/out.EXT", "Not a directory"},
      {"a folder named like the file", folder_named_like_file, "Is a directory"},
      {"/proc", "/proc/obscura_test_out.EXT", "No such file or directory"},
  };
  if (fs::is_directory("/sys/kernel")) cases.push_back({"/sys", "/sys/obscura_test_out.EXT", "Permission denied"});
  return cases;
}

// The command under a 20 s timeout (exit code 124 when it runs into it).
CommandResult run_briefly(const std::string& args) {
  return obscura::testing::run_command("timeout 20 " + obscura::testing::obscura_binary(), args);
}

std::string with_extension(std::string file, const std::string& ext) {
  const size_t at = file.find("EXT");
  if (at != std::string::npos) file.replace(at, 3, ext);
  return file;
}

// Runs `args` (which name the output as OUT) and expects the immediate, explained failure. The
// work asked for takes minutes, so an output checked only afterwards runs into the timeout (124).
void expect_refused_before_work(OutputCheck& t, const std::string& args, const std::string& ext,
                                const std::string& folder_named_like_file) {
  for (const BadPath& c : bad_paths(t, folder_named_like_file)) {
    const std::string out = with_extension(c.file, ext);
    std::string command = args;
    command.replace(command.find("OUT"), 3, out);
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = run_briefly(command);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.exit_code, 3) << c.name << ": " << command << "\n" << r.output;
    EXPECT_LT(seconds, 10) << c.name << ": " << command;
    EXPECT_NE(r.output.find(out), std::string::npos) << c.name << ": the message names the file\n" << r.output;
    EXPECT_NE(r.output.find(c.reason), std::string::npos) << c.name << ": the message says why\n" << r.output;
    EXPECT_FALSE(fs::exists(out) && !fs::is_directory(out)) << out;
    EXPECT_TRUE(t.stray_files().empty()) << c.name << ": left " << t.stray_files().front();
  }
}

// A render of minutes: 512 spp at 400x300.
const std::string kLongRender = "render builtin:cornell-box --width 400 --height 300 --spp 512 ";
// A bake of minutes: a 512^2 atlas at 4096 rays per texel.
const std::string kLongBake = "bake builtin:cornell-box --target atlas --resolution 512 --rays 4096 ";

TEST_F(OutputCheck, RenderImage) {
  expect_refused_before_work(*this, kLongRender + "-o OUT", "png", path("folder.png"));
  expect_refused_before_work(*this, kLongRender + "-o " + path("fine.exr") + " -o OUT", "png", path("folder.png"));
}

TEST_F(OutputCheck, RenderStatsJson) {
  expect_refused_before_work(*this, kLongRender + "-o " + path("fine.png") + " --stats-json OUT", "json",
                             path("folder.json"));
}

TEST_F(OutputCheck, BakeOutputs) {
  expect_refused_before_work(*this, kLongBake + "-o OUT", "exr", path("folder.png"));
  expect_refused_before_work(*this, "bake builtin:cornell-box --rays 1000000 -o OUT", "csv", path("folder.csv"));
}

TEST_F(OutputCheck, BakePreviewStatsAndCheckpoint) {
  expect_refused_before_work(*this, kLongBake + "-o " + path("fine.exr") + " --preview OUT", "png", path("folder.png"));
  expect_refused_before_work(*this, kLongBake + "--stats-json OUT", "json", path("folder.json"));
  expect_refused_before_work(*this, kLongBake + "-o " + path("fine.exr") + " --checkpoint OUT", "ckpt",
                             path("folder.ckpt"));
}

TEST_F(OutputCheck, StudyFolders) {
  // The output folder itself cannot be made: under a regular file, in /proc.
  for (const std::string& out : {path("file.txt/study"), std::string("/proc/obscura_test_study")}) {
    for (const std::string& study : {std::string("study samplers builtin:cornell-box --reference-rays 65536 "),
                                     std::string("study sparse builtin:cornell-box --obs-rays 65536 ")}) {
      const auto start = std::chrono::steady_clock::now();
      const CommandResult r = run_briefly(study + "--out " + out);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      EXPECT_EQ(r.exit_code, 3) << study << out << "\n" << r.output;
      EXPECT_LT(seconds, 10) << study << out;
      EXPECT_NE(r.output.find(out), std::string::npos) << r.output;
    }
  }
  // A file in it named like a folder the study writes.
  fs::create_directories(path("s/samplers.csv"));
  const CommandResult r = run_briefly("study samplers builtin:cornell-box --out " + path("s"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("Is a directory"), std::string::npos) << r.output;
}

// A folder without write permission: root may write anywhere, so this case only means something
// for other users (the /sys and /proc cases above fail for root too).
TEST_F(OutputCheck, ReadOnlyFolderForUsersOtherThanRoot) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders; /sys and /proc stand in for it";
  fs::create_directories(path("ro"));
  fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  const CommandResult r = run_obscura(kLongRender + "-o " + path("ro/x.png"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("Permission denied"), std::string::npos) << r.output;
  const CommandResult b = run_obscura(kLongBake + "-o " + path("ro/x.exr"));
  EXPECT_EQ(b.exit_code, 3) << b.output;
  fs::permissions(path("ro"), fs::perms::owner_all);
}

// The rename would replace a fifo or a device node (/dev/null, for root): refused, not replaced.
TEST_F(OutputCheck, SpecialFileIsNotReplaced) {
  ASSERT_EQ(::mkfifo(path("fifo.json").c_str(), 0644), 0);
  const CommandResult r =
      run_briefly("render builtin:cornell-box --width 8 --height 8 --spp 1 -o " + path("x.png") + " --stats-json " +
                  path("fifo.json"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("not a regular file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::is_regular_file(path("fifo.json"))) << "the render replaced the fifo";
  EXPECT_FALSE(fs::exists(path("x.png"))) << "refused before the render";
}

}  // namespace
