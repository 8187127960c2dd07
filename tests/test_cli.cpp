// The aamopt command line, tested by running the real binary (built next to
// this test in the build root) with posix_spawn and looking at its exit
// code, stdout, stderr and the files it writes.
//
// Expected values come from reading the inputs by other means (grep/awk
// counts noted beside each, or documents written here by hand), never from
// aamopt's own output.
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <poll.h>
#include <regex>
#include <set>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- running aamopt --------------------------------------------------------

struct Outcome {
  int code = -1; ///< exit code, or -1 when killed by a signal
  std::string out, err;

  std::vector<std::string> err_lines() const { return lines(err); }
  std::vector<std::string> out_lines() const { return lines(out); }
  static std::vector<std::string> lines(const std::string& s) {
    std::vector<std::string> v;
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);)
      v.push_back(l);
    return v;
  }
};

std::string aamopt() {
  return aam::testing::binary_dir() + "/aamopt";
}

/// Runs aamopt with `args`, capturing stdout and stderr.
Outcome run(const std::vector<std::string>& args) {
  Outcome result;
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
    posix_spawn_file_actions_addclose(&actions, fd);

  std::string program = aamopt();
  std::vector<char*> argv;
  argv.push_back(program.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy)
    argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (spawned != 0) {
    ADD_FAILURE() << "cannot run " << program << ": " << std::strerror(spawned);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    return result;
  }

  // Read both pipes until both close, so a full pipe never blocks the child.
  std::array<pollfd, 2> fds{{{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_count = 2;
  while (open_count > 0) {
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[65536];
      ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_count;
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string describe(const Outcome& r) {
  return "exit " + std::to_string(r.code) + "\n--- stdout:\n" + r.out + "--- stderr:\n" + r.err;
}

// ---- files -----------------------------------------------------------------

/// A fresh directory, removed with its contents at the end of the test.
class TempDir {
public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "aamopt-test-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    // Read-only directories made by a test must become writable to go.
    for (auto it = fs::recursive_directory_iterator(path_, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_directory(ec)) fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

private:
  fs::path path_;
};

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << path;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Text with LF line ends written as CR LF, like the exporters.
std::string crlf(const std::string& lf) {
  std::string out;
  for (char c : lf) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

json info_json(const std::string& path) {
  Outcome r = run({"info", "--json", path});
  EXPECT_EQ(r.code, 0) << describe(r);
  json j = json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "not JSON: " << r.out;
  return j;
}

/// True when `line` is `FILE:LINE:COL: error: ...` for this file and line.
bool is_error_at(const std::string& line, const std::string& file, int line_number) {
  std::string prefix = file + ":" + std::to_string(line_number) + ":";
  if (line.compare(0, prefix.size(), prefix) != 0) return false;
  return std::regex_search(line.substr(prefix.size()), std::regex("^[0-9]+: error: "));
}

size_t count_lines_matching(const std::vector<std::string>& lines, const std::string& pattern) {
  std::regex re(pattern);
  return static_cast<size_t>(std::count_if(lines.begin(), lines.end(),
                                           [&](const std::string& l) { return std::regex_search(l, re); }));
}

// ---- a small document, written by hand ---------------------------------------

// A unit square in the z = 0 plane: 4 vertices, 2 triangles (0 1 2 and
// 0 2 3) in one group, smoothing mask 1, one UV stream whose 4 texture
// vertices are the square's corners. Line numbers (from 1) matter to the
// malformed-input tests: V_List: is line 15, the vertices are lines 16-19,
// TV_List: line 20, I_List: line 25, the first I: line 27, ENDGROUP line 31.
const char* const kQuad = "AAM_MESH\n"     // 1
                          "MATERIALS\n"    // 2
                          "MatCount: 0\n"  // 3
                          "ENDMATERIALS\n" // 4
                          "GEOMETRY SmGEnabled\n"
                          "NObj: 1\n" // 6
                          "NFrames: 1\n"
                          "Animation_mode: None\n"
                          "Frame: 0\n" // 9
                          "{\n"
                          "\tObj: 0 Quad\n" // 11
                          "\tPar: -1\n"
                          "\t{\n"
                          "\tMatID: -1\n"     // 14
                          "\tV_List: 4\n"     // 15
                          "\t\t0.0 0.0 0.0\n" // 16
                          "\t\t1.0 0.0 0.0\n" // 17
                          "\t\t1.0 1.0 0.0\n" // 18
                          "\t\t0.0 1.0 0.0\n" // 19
                          "\tTV_List: 4\n"    // 20
                          "\t\t0.0 0.0\n"
                          "\t\t1.0 0.0\n"
                          "\t\t1.0 1.0\n"
                          "\t\t0.0 1.0\n"     // 24
                          "\tI_List: 2 1\n"   // 25
                          "\t\tNEWGROUP: 0\n" // 26
                          "\t\tI: 0 1 2 1\n"  // 27
                          "\t\tTI: 0 1 2\n"   // 28
                          "\t\tI: 0 2 3 1\n"  // 29
                          "\t\tTI: 0 2 3\n"   // 30
                          "\t\tENDGROUP\n"    // 31
                          "\t}\n"
                          "}\n"
                          "ENDGEOMETRY\n";

/// kQuad with the first occurrence of `from` replaced by `to`.
std::string quad_with(const std::string& from, const std::string& to) {
  std::string s = kQuad;
  size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

using Tri = std::array<std::array<float, 3>, 3>;

/// The triangles of a document as position triples, each rotated so that
/// its smallest corner comes first (the winding is kept).
std::multiset<Tri> triangles_of(const aam::Document& doc) {
  std::multiset<Tri> out;
  for (const aam::Object& o : doc.objects)
    for (const aam::Group& g : o.groups)
      for (const aam::Triangle& t : g.triangles) {
        Tri tri;
        for (int k = 0; k < 3; ++k) {
          const aam::Vec3& p = o.positions[t.v[k]];
          tri[k] = {p.x, p.y, p.z};
        }
        std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
        out.insert(tri);
      }
  return out;
}

std::multiset<Tri> triangles_of_file(const std::string& path) {
  aam::ReadResult r = aam::read_file(path);
  EXPECT_TRUE(r.ok()) << (r.error() ? r.error()->format() : path);
  return r.ok() ? triangles_of(*r.document) : std::multiset<Tri>{};
}

// ---- help, version, exit codes -----------------------------------------------

TEST(Cli, HelpListsCommandsAndExitCodes) {
  Outcome r = run({"--help"});
  ASSERT_EQ(r.code, 0) << describe(r);
  for (const char* text : {"info", "validate", "convert", "0  success", "1  invalid input", "2  usage error",
                           "3  I/O failure", "Examples:"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, EachCommandHasHelpWithAnExample) {
  for (const char* command : {"info", "validate", "convert"}) {
    Outcome r = run({command, "--help"});
    EXPECT_EQ(r.code, 0) << command << "\n" << describe(r);
    EXPECT_NE(r.out.find("Example"), std::string::npos) << command << "\n" << r.out;
  }
  // convert --help says what each format keeps.
  Outcome r = run({"convert", "--help"});
  for (const char* text : {".obj", ".ply", ".off", ".stl", "UV layer 0", "UV layer 1", "smoothing groups"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
}

TEST(Cli, Version) {
  Outcome r = run({"--version"});
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.out.rfind("aamopt ", 0), 0u) << r.out;
}

TEST(Cli, UsageErrorsExitTwoWithOneLineOnStderr) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad);
  const std::vector<std::vector<std::string>> cases = {
      {},                      // no command
      {"frobnicate"},          // unknown command
      {"info"},                // missing FILE
      {"info", "--bogus", in}, // unknown option
      {"info", in, in},        // one FILE only
      {"validate"},            // missing FILE...
      {"convert", in},         // missing OUT
      {"convert", in, dir / "o.aam", "--binary", "--text"},
      {"convert", in, dir / "o.aam", "--eol", "cr"},
      {"convert", in, dir / "o.aam", "--precision", "99"},
      {"convert", in, dir / "o.aam", "--precision", "x"},
      {"convert", in, dir / "o.xyz"},               // unknown output format
      {"convert", dir / "quad.txt", dir / "o.aam"}, // unknown input format
      {"convert", in, dir / "o.obj", "--binary"},   // OBJ has no binary form
      {"convert", in, dir / "o.obj", "--eol", "lf"},
      {"convert", in, dir / "o.aam", "--binary", "--eol", "lf"},
  };
  for (const auto& args : cases) {
    Outcome r = run(args);
    std::string cmd;
    for (const auto& a : args)
      cmd += " " + a;
    EXPECT_EQ(r.code, 2) << cmd << "\n" << describe(r);
    EXPECT_EQ(r.err_lines().size(), 1u) << cmd << "\n" << describe(r);
    EXPECT_TRUE(r.out.empty()) << cmd << "\n" << describe(r);
  }
  EXPECT_FALSE(fs::exists(dir / "o.aam"));
  EXPECT_FALSE(fs::exists(dir / "o.obj"));
}

TEST(Cli, IoFailuresExitThree) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad);

  Outcome r = run({"info", dir / "missing.aam"});
  EXPECT_EQ(r.code, 3) << describe(r);
  ASSERT_EQ(r.err_lines().size(), 1u) << describe(r);
  EXPECT_EQ(r.err_lines()[0].rfind(dir / "missing.aam" + ": error: ", 0), 0u) << r.err;

  r = run({"info", dir.path().string()}); // a directory
  EXPECT_EQ(r.code, 3) << describe(r);

  r = run({"validate", dir / "missing.aam"});
  EXPECT_EQ(r.code, 3) << describe(r);

  r = run({"convert", dir / "missing.aam", dir / "o.aam"});
  EXPECT_EQ(r.code, 3) << describe(r);
  r = run({"convert", dir / "missing.obj", dir / "o.aam"});
  EXPECT_EQ(r.code, 3) << describe(r);

  // Output into a directory that does not exist, or "under" a regular file.
  for (const std::string& out : {dir / "no/such/dir/o.aam", in + "/o.aam", dir / "no/such/dir/o.obj"}) {
    r = run({"convert", in, out});
    EXPECT_EQ(r.code, 3) << out << "\n" << describe(r);
    ASSERT_EQ(r.err_lines().size(), 1u) << describe(r);
    EXPECT_EQ(r.err_lines()[0].rfind(out + ": error: ", 0), 0u) << r.err;
  }
  // OUT is a directory.
  fs::create_directory(dir / "sub.aam");
  r = run({"convert", in, dir / "sub.aam"});
  EXPECT_EQ(r.code, 3) << describe(r);

  // A read-only directory (meaningless for root, who may write anyway).
  if (::geteuid() != 0) {
    fs::create_directory(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    for (const char* name : {"ro/o.aam", "ro/o.obj"}) {
      r = run({"convert", in, dir / name});
      EXPECT_EQ(r.code, 3) << name << "\n" << describe(r);
      EXPECT_EQ(r.err_lines().size(), 1u) << describe(r);
    }
    EXPECT_TRUE(fs::is_empty(dir / "ro")) << "a temporary file was left behind";
  }
}

TEST(Cli, SuccessExitsZero) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad);
  EXPECT_EQ(run({"info", in}).code, 0);
  EXPECT_EQ(run({"info", "--json", in}).code, 0);
  EXPECT_EQ(run({"validate", in}).code, 0);
  EXPECT_EQ(run({"convert", in, dir / "o.aam"}).code, 0);
  // Only the output is left: no temporary files.
  size_t entries =
      static_cast<size_t>(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()));
  EXPECT_EQ(entries, 2u);
}

// ---- in-place rules -----------------------------------------------------------

TEST(Cli, InputIsNeverOverwrittenWithoutInPlace) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, crlf(kQuad) + "\r\n"); // not the writer's exact bytes
  // An old modification time, so that any write would show.
  struct timespec times[2] = {{1000000000, 0}, {1000000000, 0}};
  ASSERT_EQ(::utimensat(AT_FDCWD, in.c_str(), times, 0), 0);
  std::string before = read_file(in);

  fs::create_symlink(in, dir / "link.aam");
  fs::create_hard_link(in, dir / "hard.aam");
  for (const std::string& out :
       {in, dir / "." + std::string("/quad.aam"), dir / "link.aam", dir / "hard.aam"}) {
    Outcome r = run({"convert", in, out, "--binary"});
    EXPECT_EQ(r.code, 2) << out << "\n" << describe(r);
    ASSERT_EQ(r.err_lines().size(), 1u) << describe(r);
    EXPECT_NE(r.err.find("--in-place"), std::string::npos) << r.err;
  }
  struct stat st {};
  ASSERT_EQ(::stat(in.c_str(), &st), 0);
  EXPECT_EQ(st.st_mtim.tv_sec, 1000000000);
  EXPECT_EQ(read_file(in), before);

  // --in-place with another OUT is refused too.
  Outcome r = run({"convert", in, dir / "other.aam", "--in-place"});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_FALSE(fs::exists(dir / "other.aam"));
  EXPECT_EQ(read_file(in), before);
}

TEST(Cli, InPlaceRewritesTheInput) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad);
  write_file(dir / "orig.aam", kQuad);
  Outcome r = run({"convert", in, "--in-place", "--binary"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(read_file(in).rfind("BINARY", 0), 0u);
  EXPECT_EQ(triangles_of_file(in), triangles_of_file(dir / "orig.aam"));
  r = run({"convert", in, in, "--in-place"});
  ASSERT_EQ(r.code, 0) << describe(r);
  // Back to text with CR LF line ends.
  std::string text = read_file(in);
  EXPECT_EQ(text.rfind("AAM_MESH\r\n", 0), 0u) << text;
  EXPECT_EQ(triangles_of_file(in), triangles_of_file(dir / "orig.aam"));
  fs::remove(dir / "orig.aam");
  // Nothing else in the directory: the temporaries were renamed.
  size_t entries =
      static_cast<size_t>(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()));
  EXPECT_EQ(entries, 1u);
}

// ---- AAM -> AAM ---------------------------------------------------------------

TEST(Cli, ConvertDefaultsToTextWithCrLf) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad); // LF line ends
  ASSERT_EQ(run({"convert", in, dir / "a.aam"}).code, 0);
  ASSERT_EQ(run({"convert", in, dir / "lf.aam", "--eol", "lf"}).code, 0);
  std::string a = read_file(dir / "a.aam"), lf = read_file(dir / "lf.aam");
  EXPECT_EQ(lf.find('\r'), std::string::npos);
  EXPECT_EQ(a, crlf(lf));
  EXPECT_EQ(triangles_of_file(dir / "a.aam"), triangles_of_file(in));
  // A binary input gives text again by default, not the input's encoding.
  ASSERT_EQ(run({"convert", in, dir / "b.aam", "--binary"}).code, 0);
  ASSERT_EQ(run({"convert", dir / "b.aam", dir / "c.aam"}).code, 0);
  EXPECT_EQ(read_file(dir / "c.aam"), a);
  // Exporter style: 4 decimals.
  ASSERT_EQ(run({"convert", in, dir / "p4.aam", "--precision", "4", "--eol", "lf"}).code, 0);
  std::string p4 = read_file(dir / "p4.aam");
  EXPECT_NE(p4.find("\t1.0000 1.0000 0.0000\n"), std::string::npos) << p4;
}

TEST(Cli, ConvertChainOnRealFiles) {
  AAM_REQUIRE_REAL_FILES();
  TempDir dir;
  std::string a = dir / "a.aam", b = dir / "b.aam", c = dir / "c.aam";
  for (const std::string& f : aam::testing::real_files()) {
    SCOPED_TRACE(f);
    Outcome r = run({"convert", f, a});
    ASSERT_EQ(r.code, 0) << describe(r);
    r = run({"convert", a, b, "--binary"});
    ASSERT_EQ(r.code, 0) << describe(r);
    r = run({"convert", b, c});
    ASSERT_EQ(r.code, 0) << describe(r);
    EXPECT_EQ(read_file(a), read_file(c)) << "a.aam and c.aam differ";
    EXPECT_EQ(read_file(b).rfind("BINARY", 0), 0u) << "b.aam is not binary";

    json jf = info_json(f), jc = info_json(c), jb = info_json(b);
    EXPECT_EQ(jb["encoding"], "binary");
    EXPECT_EQ(jc["encoding"], "text");
    EXPECT_EQ(jc["line_end"], "crlf");
    for (json* j : {&jf, &jc}) {
      j->erase("encoding");
      j->erase("line_end");
    }
    EXPECT_EQ(jf, jc) << "info --json differs beyond encoding and line_end";
  }
}

TEST(Cli, ValidateAcceptsEveryRealFile) {
  AAM_REQUIRE_REAL_FILES();
  std::vector<std::string> args = {"validate"};
  for (const std::string& f : aam::testing::real_files())
    args.push_back(f);
  Outcome r = run(args);
  EXPECT_EQ(r.code, 0) << describe(r);
  // Only notes (missing textures) may appear; every stdout line is a diagnostic.
  for (const std::string& line : r.out_lines()) {
    EXPECT_TRUE(std::regex_search(line, std::regex(": note: "))) << line;
    EXPECT_TRUE(std::regex_search(line, std::regex("^.+:[0-9]+:[0-9]+: (error|warning|note): "))) << line;
  }
}

// ---- info --json against counts made by hand ------------------------------------

std::string real_file(const std::string& name) {
  return *aam::testing::shared_dir() + "/data/aam-real/" + name;
}

bool has_real_file(const std::string& name) {
  return aam::testing::shared_dir() && fs::exists(real_file(name));
}

float as_float(const json& j) {
  return static_cast<float>(j.get<double>());
}

TEST(Cli, InfoCountsMatchAHandCountOfAPlainTextFile) {
  AAM_REQUIRE_REAL_FILES();
  if (!has_real_file("Shapes_cone.aam")) GTEST_SKIP() << "Shapes_cone.aam is not in the corpus";
  // Shapes_cone.aam (Blender exporter, no header, no material). Counted with
  //   grep -c '^\s*I:' -> 64; grep -c NEWGROUP -> 1 (id 0); TI: lines -> 0;
  //   awk over the lines of 3 numbers after V_List: -> 34 vertices, whose
  //   per-axis min is -1 -1 -1 and max 1 1 1; MatCount: 0, MatID: -1.
  json j = info_json(real_file("Shapes_cone.aam"));
  EXPECT_EQ(j["header"], nullptr);
  EXPECT_EQ(j["encoding"], "text");
  EXPECT_EQ(j["line_end"], "crlf"); // `file` says: with CRLF line terminators
  EXPECT_EQ(j["materials"].size(), 0u);
  ASSERT_EQ(j["objects"].size(), 1u);
  const json& o = j["objects"][0];
  EXPECT_EQ(o["name"], "Cone");
  EXPECT_EQ(o["material_id"], -1);
  EXPECT_EQ(o["vertex_count"], 34);
  EXPECT_EQ(o["texture_vertex_count"], 0);
  EXPECT_EQ(o["triangle_count"], 64);
  EXPECT_EQ(o["group_count"], 1);
  EXPECT_EQ(o["groups"][0]["id"], 0);
  EXPECT_EQ(o["groups"][0]["uv_streams"], 0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(as_float(o["bounding_box"]["min"][k]), -1.0f);
    EXPECT_EQ(as_float(o["bounding_box"]["max"][k]), 1.0f);
  }
  EXPECT_EQ(j["totals"]["triangle_count"], 64);
  EXPECT_EQ(j["totals"]["vertex_count"], 34);
}

TEST(Cli, InfoCountsMatchAHandCountOfAMultiMaterialFile) {
  AAM_REQUIRE_REAL_FILES();
  if (!has_real_file("shapes_streetlamp3.AAM")) GTEST_SKIP() << "shapes_streetlamp3.AAM is not in the corpus";
  // shapes_streetlamp3.AAM (3ds Max exporter). Counted with grep: header
  // AAM_MESH; Mat# 0 "Material #35", Class: Multi, NSubs: 2 with Sub 0
  // "metal" and Sub 1 "glass" (both Standard); MatID: 0; 392 lines of 3
  // numbers after V_List:; TV_List: 0; awk counting `I:` lines per preceding
  // NEWGROUP: group 0 has 764, group 1 has 16 (780 in all); bbox by awk
  // over the vertex lines: min (-30.1782, -29.9131, 0), max (29.8218,
  // 30.0869, 333.5).
  json j = info_json(real_file("shapes_streetlamp3.AAM"));
  EXPECT_EQ(j["header"], "AAM_MESH");
  ASSERT_EQ(j["materials"].size(), 1u);
  const json& m = j["materials"][0];
  EXPECT_EQ(m["class"], "Multi");
  ASSERT_EQ(m["sub_materials"].size(), 2u);
  EXPECT_EQ(m["sub_materials"][0]["name"], "metal");
  EXPECT_EQ(m["sub_materials"][1]["name"], "glass");
  EXPECT_EQ(m["sub_materials"][1]["sub_materials"], nullptr);
  EXPECT_EQ(j["totals"]["sub_material_count"], 2);
  ASSERT_EQ(j["objects"].size(), 1u);
  const json& o = j["objects"][0];
  EXPECT_EQ(o["material_id"], 0);
  EXPECT_EQ(o["vertex_count"], 392);
  EXPECT_EQ(o["texture_vertex_count"], 0);
  EXPECT_EQ(o["triangle_count"], 780);
  ASSERT_EQ(o["groups"].size(), 2u);
  // Group order is file order: NEWGROUP: 0 comes first.
  EXPECT_EQ(o["groups"][0]["id"], 0);
  EXPECT_EQ(o["groups"][0]["triangle_count"], 764);
  EXPECT_EQ(o["groups"][0]["sub_material"], 0);
  EXPECT_EQ(o["groups"][1]["id"], 1);
  EXPECT_EQ(o["groups"][1]["triangle_count"], 16);
  EXPECT_EQ(o["groups"][1]["sub_material"], 1);
  const json& box = o["bounding_box"];
  EXPECT_EQ(as_float(box["min"][0]), -30.1782f);
  EXPECT_EQ(as_float(box["min"][1]), -29.9131f);
  EXPECT_EQ(as_float(box["min"][2]), 0.0f);
  EXPECT_EQ(as_float(box["max"][0]), 29.8218f);
  EXPECT_EQ(as_float(box["max"][1]), 30.0869f);
  EXPECT_EQ(as_float(box["max"][2]), 333.5f);
}

TEST(Cli, InfoCountsMatchTheCountLinesOfABinaryFile) {
  AAM_REQUIRE_REAL_FILES();
  if (!has_real_file("shapes_Bench1.AAM")) GTEST_SKIP() << "shapes_Bench1.AAM is not in the corpus";
  // shapes_Bench1.AAM is binary; its tags are text: grep -a shows BINARY,
  // AAM_MESH, MatCount: 0, NObj: 1, V_List: 272, TV_List: 299,
  // I_List: 386 3 and NEWGROUP: 0, 1, 2.
  json j = info_json(real_file("shapes_Bench1.AAM"));
  EXPECT_EQ(j["encoding"], "binary");
  EXPECT_EQ(j["header"], "AAM_MESH");
  ASSERT_EQ(j["objects"].size(), 1u);
  const json& o = j["objects"][0];
  EXPECT_EQ(o["vertex_count"], 272);
  EXPECT_EQ(o["texture_vertex_count"], 299);
  EXPECT_EQ(o["triangle_count"], 386);
  ASSERT_EQ(o["groups"].size(), 3u);
  for (int g = 0; g < 3; ++g)
    EXPECT_EQ(o["groups"][g]["id"], g);
}

TEST(Cli, InfoReportsTracksAndFrames) {
  std::string character = aam::testing::data_dir() + "/spec/character.aam";
  std::string multiframe = aam::testing::data_dir() + "/spec/multiframe_box.aam";
  if (!fs::exists(character) || !fs::exists(multiframe)) GTEST_SKIP() << "data/spec is not written yet";
  // character.aam (grep): NFrames: 11, Animation_mode: Keyframe, one
  // object with Anim_Ctrl: Y and the tracks PsBez: 2, RtBez: 2, ScBez: 2.
  json c = info_json(character);
  EXPECT_EQ(c["animation_mode"], "Keyframe");
  EXPECT_EQ(c["frame_count"], 11);
  EXPECT_EQ(c["frame_labels"], json::array({0}));
  ASSERT_EQ(c["objects"].size(), 1u);
  EXPECT_EQ(c["objects"][0]["tracks"], json::parse(R"([{"kind": "PsBez", "key_count": 2},
                                                        {"kind": "RtBez", "key_count": 2},
                                                        {"kind": "ScBez", "key_count": 2}])"));
  EXPECT_EQ(c["totals"]["track_count"], 3);
  // multiframe_box.aam (grep): NFrames: 3, Animation_mode: Full, blocks
  // Frame: 0, Frame: 1 and Frame: 10, each with V_List: 8.
  json m = info_json(multiframe);
  EXPECT_EQ(m["header"], "AAM_MESH_MULTIFRAME");
  EXPECT_EQ(m["animation_mode"], "Full");
  EXPECT_EQ(m["frame_count"], 3);
  EXPECT_EQ(m["frame_labels"], json::array({0, 1, 10}));
  EXPECT_EQ(m["objects"][0]["frame_count"], 3);
  EXPECT_EQ(m["objects"][0]["vertex_count"], 8);
}

TEST(Cli, InfoJsonHasTheDocumentedShape) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad);
  json j = info_json(in);
  // Top-level keys in the documented order (docs/cli.md).
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it)
    keys.push_back(it.key());
  // note: nlohmann::json (not ordered_json) sorts keys; compare as sets and
  // check the order on the raw text.
  std::vector<std::string> documented = {
      "schema",      "header",           "encoding",     "line_end",  "smoothing_groups_enabled",
      "frame_count", "animation_mode",   "frame_labels", "materials", "objects",
      "totals",      "missing_textures", "diagnostics"};
  std::vector<std::string> sorted_documented = documented;
  std::sort(sorted_documented.begin(), sorted_documented.end());
  EXPECT_EQ(keys, sorted_documented);
  std::string text = run({"info", "--json", in}).out;
  size_t last = 0;
  for (const std::string& k : documented) {
    size_t at = text.find("\"" + k + "\":");
    ASSERT_NE(at, std::string::npos) << k;
    EXPECT_GT(at, last) << k << " is out of order";
    last = at;
  }
  EXPECT_EQ(j["schema"], "aamopt-info/1");
  EXPECT_EQ(j["header"], "AAM_MESH");
  EXPECT_EQ(j["line_end"], "lf");
  EXPECT_EQ(j["smoothing_groups_enabled"], true);
  EXPECT_EQ(j["frame_count"], 1);
  EXPECT_EQ(j["animation_mode"], "None");
  const json& o = j["objects"][0];
  EXPECT_EQ(o["name"], "Quad");
  EXPECT_EQ(o["vertex_count"], 4);
  EXPECT_EQ(o["texture_vertex_count"], 4);
  EXPECT_EQ(o["triangle_count"], 2);
  EXPECT_EQ(o["groups"][0]["uv_streams"], 1);
  EXPECT_EQ(o["groups"][0]["uv_layers"], json::array({0}));
  EXPECT_EQ(o["groups"][0]["sub_material"], nullptr);
  EXPECT_EQ(o["tracks"], json::array());
  EXPECT_EQ(o["bounding_box"]["min"], json::array({0.0, 0.0, 0.0}));
  EXPECT_EQ(o["bounding_box"]["max"], json::array({1.0, 1.0, 0.0}));
  EXPECT_EQ(j["missing_textures"], json::array());
  EXPECT_EQ(j["diagnostics"], json::array());
}

// ---- textures and warnings ------------------------------------------------------

// kQuad with one material whose Tx names `primary` and TS names
// `secondary`. The FN: lines are lines 9 and 14.
std::string textured_quad(const std::string& primary, const std::string& secondary) {
  std::string materials = "MatCount: 1\n"   // 3
                          "Mat# 0\n"        // 4
                          "{\n"             // 5
                          "\tName: Tiles\n" // 6
                          "\tTx: Y\n"       // 7
                          "\t{\n"           // 8
                          "\t\tFN: " +
                          primary +
                          "\n"          // 9
                          "\t}\n"       // 10
                          "\tTS: Y\n"   // 11
                          "\t{\n"       // 12
                          "\t\tCh: 5\n" // 13
                          "\t\tFN: " +
                          secondary +
                          "\n" // 14
                          "\t}\n"
                          "}\n";
  std::string s = quad_with("MatCount: 0\n", materials);
  size_t at = s.find("MatID: -1");
  s.replace(at, 9, "MatID: 0");
  return s;
}

TEST(Cli, MissingTexturesAreNotesNeverFailures) {
  TempDir dir;
  std::string in = dir / "tiles.aam";
  write_file(in, textured_quad("tiles.png", "Light Map.JPG"));
  // The primary texture exists with a different case (XVR runs on Windows).
  write_file(dir / "TILES.PNG", "png");
  for (bool strict : {false, true}) {
    std::vector<std::string> args = {"validate", in};
    if (strict) args.push_back("--strict");
    Outcome r = run(args);
    EXPECT_EQ(r.code, 0) << describe(r);
    ASSERT_EQ(r.out_lines().size(), 1u) << describe(r);
    EXPECT_EQ(r.out_lines()[0].rfind(in + ":14:3: note: ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("'Light Map.JPG'"), std::string::npos) << r.out;
  }
  json j = info_json(in);
  EXPECT_EQ(j["materials"][0]["primary_texture"]["exists"], true);
  EXPECT_EQ(j["materials"][0]["secondary_texture"]["exists"], false);
  EXPECT_EQ(j["materials"][0]["secondary_texture"]["channel"], 5);
  EXPECT_EQ(j["missing_textures"], json::array({"Light Map.JPG"}));
  // Two streams? No: the quad has one TI: per triangle, so with Tx and TS
  // both present the stream is layer 0.
  EXPECT_EQ(j["objects"][0]["groups"][0]["uv_layers"], json::array({0}));
  Outcome r = run({"info", in});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find(in + ":14:3: note: "), std::string::npos) << r.out;
}

TEST(Cli, StrictTurnsWarningsIntoErrors) {
  TempDir dir;
  std::string in = dir / "brace.aam";
  // A stray closing brace before ENDMATERIALS (line 4): a warning.
  write_file(in, quad_with("ENDMATERIALS\n", "}\nENDMATERIALS\n"));
  Outcome r = run({"validate", in});
  EXPECT_EQ(r.code, 0) << describe(r);
  ASSERT_EQ(r.out_lines().size(), 1u) << describe(r);
  EXPECT_EQ(r.out_lines()[0].rfind(in + ":4:", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(": warning: "), std::string::npos) << r.out;

  r = run({"validate", "--strict", in});
  EXPECT_EQ(r.code, 1) << describe(r);
  ASSERT_EQ(r.out_lines().size(), 1u) << describe(r);
  EXPECT_TRUE(is_error_at(r.out_lines()[0], in, 4)) << r.out;

  json j = info_json(in);
  ASSERT_EQ(j["diagnostics"].size(), 1u);
  EXPECT_EQ(j["diagnostics"][0]["severity"], "warning");
  EXPECT_EQ(j["diagnostics"][0]["line"], 4);
}

TEST(Cli, ValidateExitsOneWhenAnyFileHasAnError) {
  TempDir dir;
  write_file(dir / "good.aam", kQuad);
  write_file(dir / "bad.aam", quad_with("I: 0 2 3 1", "I: 0 2 9 1"));
  Outcome r = run({"validate", dir / "good.aam", dir / "bad.aam", dir / "good.aam"});
  EXPECT_EQ(r.code, 1) << describe(r);
  ASSERT_EQ(r.out_lines().size(), 1u) << describe(r);
  EXPECT_TRUE(is_error_at(r.out_lines()[0], dir / "bad.aam", 29)) << r.out;
}

// ---- malformed inputs -------------------------------------------------------------

struct Malformed {
  const char* name;
  std::string bytes;
  int line; ///< the line the error must name
};

std::vector<Malformed> malformed_inputs() {
  std::string quad = kQuad;
  return {
      {"empty", "", 1},
      // Cut after "\t\t1.0 0." on line 17: the 23 bytes left cannot hold
      // the 4 vertices V_List: announces (a vertex takes at least 6 bytes,
      // "0 0 0\n"), which the reader checks at the count, line 15.
      {"truncated_in_vertices", quad.substr(0, quad.find("1.0 0.0 0.0") + 6), 15},
      // Cut after "TI: 0 " on line 30: the index that follows is missing.
      {"truncated_in_triangle", quad.substr(0, quad.find("TI: 0 2 3") + 6), 30},
      // Cut inside ENDGROUP (line 31).
      {"truncated_in_tag", quad.substr(0, quad.find("ENDGROUP") + 5), 31},
      {"lying_count_huge", quad_with("V_List: 4", "V_List: 4000000000"), 15},
      // 400000 vertices cannot fit in the ~190 bytes that follow.
      {"lying_count", quad_with("V_List: 4", "V_List: 400000"), 15},
      {"too_few_vertices", quad_with("V_List: 4", "V_List: 5"), 20}, // TV_List: where a number should be
      {"index_out_of_range", quad_with("I: 0 2 3 1", "I: 0 2 4 1"), 29},
      {"texture_index_out_of_range", quad_with("TI: 0 1 2", "TI: 0 1 7"), 28},
      {"garbage_in_number", quad_with("1.0 1.0 0.0", "1.0 1.x 0.0"), 18},
      {"nan", quad_with("1.0 1.0 0.0", "1.0 nan 0.0"), 18},
      {"msvc_nan", quad_with("0.0 1.0 0.0", "-1.#IND 1.0 0.0"), 19},
      {"infinity", quad_with("\t\t1.0 0.0\n", "\t\tinf 0.0\n"), 22},
      {"triangle_count", quad_with("I_List: 2 1", "I_List: 3 1"), 25},
      {"crlf_garbage", crlf(quad_with("1.0 1.0 0.0", "1.0 1.0 zero")), 18},
  };
}

TEST(Cli, MalformedInputsGiveExitOneAndOneErrorLine) {
  TempDir dir;
  for (const Malformed& m : malformed_inputs()) {
    SCOPED_TRACE(m.name);
    std::string in = dir / (std::string(m.name) + ".aam");
    write_file(in, m.bytes);
    std::string out = dir / (std::string(m.name) + "-out.aam");

    Outcome info = run({"info", in});
    Outcome json_info = run({"info", "--json", in});
    Outcome validate = run({"validate", in});
    Outcome convert = run({"convert", in, out});
    Outcome to_obj = run({"convert", in, dir / (std::string(m.name) + ".obj")});
    struct Case {
      const char* what;
      const Outcome& r;
      const std::string& text; // where the diagnostic goes
    };
    for (const Case& c : {Case{"info", info, info.err}, Case{"info --json", json_info, json_info.err},
                          Case{"validate", validate, validate.out}, Case{"convert", convert, convert.err},
                          Case{"convert to OBJ", to_obj, to_obj.err}}) {
      EXPECT_EQ(c.r.code, 1) << c.what << "\n" << describe(c.r);
      std::vector<std::string> lines = Outcome::lines(c.text);
      size_t errors = count_lines_matching(lines, "^[^:]+:[0-9]+:[0-9]+: error: ");
      EXPECT_EQ(errors, 1u) << c.what << "\n" << describe(c.r);
      EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                              [&](const std::string& l) { return is_error_at(l, in, m.line); }),
                1)
          << c.what << ": expected an error on line " << m.line << "\n"
          << describe(c.r);
    }
    EXPECT_TRUE(info.out.empty()) << info.out;
    EXPECT_TRUE(json_info.out.empty()) << json_info.out;
    EXPECT_FALSE(fs::exists(out)) << "convert wrote an output for an invalid input";
  }
}

TEST(Cli, TruncatedBinaryFilesFailCleanly) {
  TempDir dir;
  std::string text = dir / "quad.aam", binary = dir / "quad-bin.aam";
  write_file(text, kQuad);
  ASSERT_EQ(run({"convert", text, binary, "--binary"}).code, 0);
  std::string bytes = read_file(binary);
  // Every prefix of the file (but the whole file, and the file without its
  // final line end) must be rejected with one
  // located error, and never crash.
  for (size_t n = 0; n + 1 < bytes.size(); ++n) {
    std::string in = dir / "cut.aam";
    write_file(in, bytes.substr(0, n));
    Outcome r = run({"validate", in});
    ASSERT_EQ(r.code, 1) << "prefix of " << n << " bytes\n" << describe(r);
    ASSERT_EQ(count_lines_matching(r.out_lines(), "^" + in + ":[0-9]+:[0-9]+: error: "), 1u)
        << "prefix of " << n << " bytes\n"
        << describe(r);
  }
}

// ---- OBJ, PLY, OFF, STL -------------------------------------------------------------

TEST(Cli, ObjExportWritesVerticesUvsAndFaces) {
  TempDir dir;
  std::string in = dir / "quad.aam", obj = dir / "quad.obj";
  write_file(in, kQuad);
  Outcome r = run({"convert", in, obj});
  ASSERT_EQ(r.code, 0) << describe(r);
  // OBJ keeps no smoothing groups: a note says so.
  EXPECT_NE(r.err.find("smoothing groups"), std::string::npos) << r.err;
  std::vector<std::string> lines = Outcome::lines(read_file(obj));
  // 4 positions; 4 distinct UVs (the square's corners, each used by a
  // corner of some triangle); 2 triangles, each corner as v/vt.
  EXPECT_EQ(count_lines_matching(lines, "^v "), 4u);
  EXPECT_EQ(count_lines_matching(lines, "^vt "), 4u);
  EXPECT_EQ(count_lines_matching(lines, "^f "), 2u);
  EXPECT_EQ(count_lines_matching(lines, "^f [0-9]+/[0-9]+ [0-9]+/[0-9]+ [0-9]+/[0-9]+$"), 2u);

  // Back to AAM: the same triangles, as position triples, with the winding.
  std::string back = dir / "back.aam";
  r = run({"convert", obj, back});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(triangles_of_file(back), triangles_of_file(in));
  json j = info_json(back);
  EXPECT_EQ(j["objects"][0]["name"], "quad"); // the file's stem
  EXPECT_EQ(j["objects"][0]["vertex_count"], 4);
  EXPECT_EQ(j["objects"][0]["texture_vertex_count"], 4);
  EXPECT_EQ(j["objects"][0]["groups"][0]["uv_streams"], 1);
  // The UVs come back on the right corners: every vertex of the square has
  // UV equal to its x y.
  aam::ReadResult rr = aam::read_file(back);
  ASSERT_TRUE(rr.ok());
  const aam::Object& o = rr.document->objects[0];
  for (size_t t = 0; t < o.groups[0].triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const aam::Vec3& p = o.positions[o.groups[0].triangles[t].v[k]];
      const aam::Vec2& uv = o.tex_coords[o.groups[0].tex[0][t][k]];
      EXPECT_EQ(uv.x, p.x);
      EXPECT_EQ(uv.y, p.y);
    }
}

TEST(Cli, ObjImportTriangulatesPolygons) {
  TempDir dir;
  // A quad face and a triangle: 3 triangles from 5 vertices; no vt.
  write_file(dir / "poly.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n");
  Outcome r = run({"convert", dir / "poly.obj", dir / "poly.aam"});
  ASSERT_EQ(r.code, 0) << describe(r);
  json j = info_json(dir / "poly.aam");
  EXPECT_EQ(j["objects"][0]["vertex_count"], 5);
  EXPECT_EQ(j["objects"][0]["triangle_count"], 3);
  EXPECT_EQ(j["objects"][0]["texture_vertex_count"], 0);
  EXPECT_EQ(j["objects"][0]["groups"][0]["uv_streams"], 0);
  EXPECT_EQ(j["objects"][0]["material_id"], -1);
}

TEST(Cli, PlyOffStlRoundTripsKeepTheTriangles) {
  TempDir dir;
  std::string in = dir / "quad.aam";
  write_file(in, kQuad);
  std::multiset<Tri> expected = triangles_of_file(in);
  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {".ply"}, {".ply", "--binary"}, {".off"}, {".stl"}, {".stl", "--binary"}, {".OBJ"}}) {
    std::string mesh = dir / ("quad" + extra[0]);
    std::vector<std::string> args = {"convert", in, mesh};
    args.insert(args.end(), extra.begin() + 1, extra.end());
    Outcome r = run(args);
    ASSERT_EQ(r.code, 0) << mesh << "\n" << describe(r);
    std::string back = dir / "back.aam";
    r = run({"convert", mesh, back});
    ASSERT_EQ(r.code, 0) << mesh << "\n" << describe(r);
    EXPECT_EQ(triangles_of_file(back), expected) << mesh;
    // STL stores corners per triangle; reading merges them by position
    // again, so all formats give the square's 4 vertices.
    EXPECT_EQ(info_json(back)["objects"][0]["vertex_count"], 4) << mesh;
    fs::remove(mesh);
  }
}

TEST(Cli, InvalidMeshFilesExitOne) {
  TempDir dir;
  write_file(dir / "bad.ply", "this is not a ply file\n");
  write_file(dir / "empty.obj", "");
  write_file(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  for (const char* name : {"bad.ply", "empty.obj", "nan.obj"}) {
    Outcome r = run({"convert", dir / name, dir / "o.aam"});
    EXPECT_EQ(r.code, 1) << name << "\n" << describe(r);
    ASSERT_EQ(r.err_lines().size(), 1u) << describe(r);
    EXPECT_EQ(r.err_lines()[0].rfind(dir / name + ": error: ", 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "o.aam"));
}

TEST(Cli, RealFilesConvertToObjWithEveryTriangle) {
  AAM_REQUIRE_REAL_FILES();
  TempDir dir;
  for (const std::string& f : aam::testing::real_files()) {
    SCOPED_TRACE(f);
    std::string obj = dir / "x.obj", back = dir / "back.aam";
    Outcome r = run({"convert", f, obj});
    ASSERT_EQ(r.code, 0) << describe(r);
    r = run({"convert", obj, back});
    ASSERT_EQ(r.code, 0) << describe(r);
    // All objects of frame 0 merge into one mesh, triangles unchanged.
    EXPECT_EQ(triangles_of_file(back), triangles_of_file(f));
  }
}

} // namespace
