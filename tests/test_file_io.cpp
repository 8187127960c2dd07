// File I/O rules of libaamio (aamio.h): what read_bytes refuses, where a
// write to a path lands (resolve_output), writes that appear together, and
// the temporaries a signal handler can remove.
#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

class FileIo : public ::testing::Test {
protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "aam-fileio-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  size_t entries() const {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) {
      (void)e;
      ++n;
    }
    return n;
  }
  fs::path dir_;
};

TEST_F(FileIo, ReadBytesRefusesWhatIsNotARegularFileAtOnce) {
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0644), 0);
  std::string why;
  EXPECT_FALSE(aam::read_bytes(at("fifo"), &why)); // a blocking open would wait here forever
  EXPECT_NE(why.find("FIFO"), std::string::npos) << why;
  EXPECT_FALSE(aam::read_bytes(dir_.string(), &why));
  EXPECT_NE(why.find("directory"), std::string::npos) << why;
  std::ofstream(at("file")) << "abc";
  fs::create_symlink("file", at("link"));
  EXPECT_EQ(aam::read_bytes(at("link"), &why), std::optional<std::string>("abc")) << "links are followed";
}

TEST_F(FileIo, ResolveOutputFollowsLinksAndRefusesSpecialFiles) {
  std::string target;
  EXPECT_TRUE(aam::resolve_output(at("new.aam"), &target).ok());
  EXPECT_EQ(target, at("new.aam"));
  std::ofstream(at("real.aam")) << "x";
  fs::create_symlink("real.aam", at("l1"));
  fs::create_symlink(at("l1"), at("l2")); // absolute, to a link
  ASSERT_TRUE(aam::resolve_output(at("l2"), &target).ok());
  EXPECT_EQ(target, at("real.aam"));
  fs::create_symlink("nowhere", at("dangling"));
  EXPECT_EQ(aam::resolve_output(at("dangling"), &target).code, aam::Status::Code::IoError);
  fs::create_symlink("loop2", at("loop1"));
  fs::create_symlink("loop1", at("loop2"));
  EXPECT_EQ(aam::resolve_output(at("loop1"), &target).code, aam::Status::Code::IoError);
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0644), 0);
  aam::Status s = aam::resolve_output(at("fifo"), &target);
  EXPECT_EQ(s.code, aam::Status::Code::IoError);
  EXPECT_NE(s.message.find("FIFO"), std::string::npos) << s.message;
  EXPECT_EQ(aam::resolve_output(dir_.string(), &target).code, aam::Status::Code::IoError);
}

TEST_F(FileIo, LiveTemporariesCanBeRemovedFromASignalHandler) {
  std::string a, b;
  ASSERT_TRUE(aam::write_temporary(at("a.aam"), "A", &a).ok());
  ASSERT_TRUE(aam::write_temporary(at("b.aam"), "B", &b).ok());
  ASSERT_TRUE(aam::rename_temporary(b, at("b.aam")).ok());
  EXPECT_EQ(entries(), 2u) << "a's temporary and b";
  aam::remove_live_temporaries();
  EXPECT_FALSE(fs::exists(a)) << "a's temporary was still live";
  EXPECT_TRUE(fs::exists(at("b.aam"))) << "a renamed file is no temporary any more";
  EXPECT_EQ(entries(), 1u);
}

TEST_F(FileIo, FilesWrittenTogetherAppearTogetherOrNotAtAll) {
  const std::string one = "1", two = "2";
  ASSERT_TRUE(aam::write_files_atomic({{at("x"), one}, {at("y"), two}}).ok());
  EXPECT_TRUE(fs::exists(at("x")) && fs::exists(at("y")));
  // The second target cannot be written (a FIFO): neither file changes.
  ASSERT_EQ(::mkfifo(at("f").c_str(), 0644), 0);
  size_t failed = 9;
  aam::Status s = aam::write_files_atomic({{at("x"), two}, {at("f"), one}}, {}, &failed);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(failed, 1u);
  std::ifstream x(at("x"));
  std::string kept;
  x >> kept;
  EXPECT_EQ(kept, "1");
  // Cancelled between the temporaries and the renames: nothing left.
  s = aam::write_files_atomic({{at("z"), one}}, [] { return false; });
  EXPECT_EQ(s.code, aam::Status::Code::Cancelled);
  EXPECT_FALSE(fs::exists(at("z")));
  EXPECT_EQ(entries(), 3u) << "x, y and the FIFO; no temporary";
}

} // namespace
