// What aamopt does with files that are not plain regular files: FIFOs,
// device nodes, directories and symbolic links as inputs and outputs, and
// the plugin search rules. Special files are made with mkfifo/mknod in a
// temporary directory, never in the real /dev. Every run has a deadline: a
// hang is a failure, not a stuck test.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace aam::testing;

namespace {

constexpr int kDeadlineMs = 20000;
const std::vector<std::string> kCoreOnly = {"AAMOPT_PLUGIN_PATH="};

std::string boxes() {
  return source_dir() + "/data/spec/boxes.aam";
}

/// A FIFO at `path` (a GoogleTest failure when it cannot be made).
void make_fifo(const std::string& path) {
  ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0) << path << ": " << std::strerror(errno);
}

/// A character device with /dev/null's numbers (1, 3) at `path`: needs root,
/// which the CI and setup scripts run as.
bool make_null_device(const std::string& path) {
  return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
}

bool is_fifo(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

TEST(CliFiles, AnOutputThatIsNotARegularFileIsRefusedAndLeftAlone) {
  TempDir dir;
  const std::string fifo = dir / "fifo.aam", dev = dir / "null.aam", sub = dir / "sub.aam";
  make_fifo(fifo);
  fs::create_directory(sub);
  const bool have_device = make_null_device(dev);
  if (!have_device) ADD_FAILURE() << "mknod needs root (CI runs as root): " << std::strerror(errno);
  std::vector<std::vector<std::string>> cases;
  for (const std::string& out : {fifo, dev, sub}) {
    cases.push_back({"optimize", boxes(), "-o", out});
    cases.push_back({"convert", boxes(), out});
    cases.push_back({"optimize", boxes(), "-o", dir / "ok.aam", "--json", out});
  }
  cases.push_back({"convert", boxes(), dir / "fifo.obj"});
  make_fifo(dir / "fifo.obj");
  for (const auto& args : cases) {
    std::string cmd;
    for (const auto& a : args)
      cmd += " " + a;
    SCOPED_TRACE(cmd);
    Outcome r = run(args, kCoreOnly, kDeadlineMs);
    EXPECT_FALSE(r.timed_out) << describe(r);
    EXPECT_EQ(r.code, 3) << describe(r);
    if (r.err_lines().size() != 1) {
      ADD_FAILURE() << "expected one line\n" << describe(r);
      continue;
    }
    EXPECT_NE(r.err.find("only a regular file is replaced"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(is_fifo(fifo));
  EXPECT_TRUE(is_fifo(dir / "fifo.obj"));
  EXPECT_TRUE(fs::is_directory(sub));
  if (have_device) {
    EXPECT_TRUE(fs::is_character_file(dev));
  }
  EXPECT_FALSE(fs::exists(dir / "ok.aam")) << "a refused report writes nothing";
}

TEST(CliFiles, ASymbolicLinkAsOutputIsWrittenThroughAndKept) {
  TempDir dir;
  const std::string target = dir / "real.aam", link = dir / "link.aam";
  write_file(target, "not yet an AAM file");
  ::chmod(target.c_str(), 0640);
  fs::create_symlink("real.aam", link); // relative: against the link's directory
  Outcome r = run({"convert", boxes(), link, "-q"}, kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::is_symlink(link)) << "the link is kept";
  EXPECT_EQ(fs::read_symlink(link), "real.aam");
  // The target has the new bytes, and its own permissions.
  Outcome again = run({"convert", boxes(), dir / "plain.aam", "-q"}, kCoreOnly, kDeadlineMs);
  ASSERT_EQ(again.code, 0) << describe(again);
  EXPECT_EQ(read_file(target), read_file(dir / "plain.aam"));
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  // A chain of links ends at the same file.
  fs::create_symlink("link.aam", dir / "link2.aam");
  r = run({"optimize", boxes(), "-o", dir / "link2.aam", "-q"}, kCoreOnly, kDeadlineMs);
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::is_symlink(dir / "link2.aam"));
  // No temporary is left beside either name.
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 4u) << "real, link, link2, plain";
}

TEST(CliFiles, ADanglingLinkAsOutputIsRefused) {
  TempDir dir;
  fs::create_symlink("nowhere.aam", dir / "dangling.aam");
  Outcome r = run({"convert", boxes(), dir / "dangling.aam"}, kCoreOnly, kDeadlineMs);
  EXPECT_EQ(r.code, 3) << describe(r);
  EXPECT_NE(r.err.find("dangling"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "nowhere.aam"));
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.aam"));
}

TEST(CliFiles, AnInputThatIsNotARegularFileIsRefusedAtOnce) {
  TempDir dir;
  for (const char* name : {"in.aam", "in.obj", "in.ply", "in.off", "in.stl", "p.json"})
    make_fifo(dir / name);
  fs::create_directory(dir / "dir.obj");
  fs::create_directory(dir / "dir.stl");
  const std::string ok = boxes(), out = dir / "o.aam";
  const std::vector<std::vector<std::string>> cases = {
      {"info", dir / "in.aam"},
      {"validate", dir / "in.aam"},
      {"optimize", dir / "in.aam", "-o", out},
      {"convert", dir / "in.aam", out},
      {"convert", dir / "in.obj", out},
      {"convert", dir / "in.ply", out},
      {"convert", dir / "in.off", out},
      {"convert", dir / "in.stl", out},
      {"convert", dir / "dir.obj", out},
      {"convert", dir / "dir.stl", out},
      {"compare", ok, dir / "in.obj"},
      {"run", dir / "p.json", ok, "-o", out},
  };
  for (const auto& args : cases) {
    std::string cmd;
    for (const auto& a : args)
      cmd += " " + a;
    SCOPED_TRACE(cmd);
    Outcome r = run(args, kCoreOnly, kDeadlineMs);
    EXPECT_FALSE(r.timed_out) << "hung on a special file: " << describe(r);
    EXPECT_EQ(r.code, 3) << describe(r);
    // (validate prints its diagnostics on stdout)
    EXPECT_NE((r.err + r.out).find("not a regular file"), std::string::npos) << describe(r);
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliFiles, PluginsComeOnlyFromTrustedPlaces) {
  TempDir dir;
  const std::string plugins = aam::testing::binary_dir() + "/test-plugins/good";
  // A relative AAMOPT_PLUGIN_PATH entry is not searched.
  Outcome r = run({"filters"}, {"AAMOPT_PLUGIN_PATH=test-plugins/good"}, kDeadlineMs);
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_NE(r.err.find("test-plugins/good: warning: AAMOPT_PLUGIN_PATH entries must be absolute paths"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("test_params"), std::string::npos) << "nothing loaded from it";
  // A directory every user may write to is not searched.
  const std::string open_dir = dir / "open";
  fs::create_directory(open_dir);
  fs::copy_file(plugins + "/aamopt_filter_testgood.so", open_dir + "/aamopt_filter_testgood.so");
  ::chmod(open_dir.c_str(), 0777);
  r = run({"filters"}, {"AAMOPT_PLUGIN_PATH=" + open_dir}, kDeadlineMs);
  EXPECT_NE(r.err.find(open_dir + ": warning: plugin directory is writable by every user; not searched"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("test_params"), std::string::npos);
  // ... nor a library every user may write to, in a safe directory.
  ::chmod(open_dir.c_str(), 0755);
  ::chmod((open_dir + "/aamopt_filter_testgood.so").c_str(), 0666);
  r = run({"filters"}, {"AAMOPT_PLUGIN_PATH=" + open_dir}, kDeadlineMs);
  EXPECT_NE(r.err.find("aamopt_filter_testgood.so: warning: is writable by every user; not loaded"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("test_params"), std::string::npos);
  // Once safe, it loads.
  ::chmod((open_dir + "/aamopt_filter_testgood.so").c_str(), 0644);
  r = run({"filters"}, {"AAMOPT_PLUGIN_PATH=" + open_dir}, kDeadlineMs);
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("test_params"), std::string::npos);
  // A FIFO named like a plugin is skipped at once.
  make_fifo(open_dir + "/aamopt_filter_zfifo.so");
  r = run({"filters"}, {"AAMOPT_PLUGIN_PATH=" + open_dir}, kDeadlineMs);
  EXPECT_FALSE(r.timed_out) << describe(r);
  EXPECT_NE(r.err.find("aamopt_filter_zfifo.so: warning: not a regular file; not loaded"), std::string::npos)
      << r.err;
}

} // namespace
