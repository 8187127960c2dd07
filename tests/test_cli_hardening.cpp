// What a hostile or unlucky input meets in the command line: names that
// carry terminal escapes or bytes that are not UTF-8, numbers a JSON library
// cannot hold, measuring that must stay bounded, LOD levels that miss their
// targets, and signals in the middle of a run.
#include "cli_run.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace aam::testing;
using nlohmann::json;

extern char** environ;

namespace {

const std::vector<std::string> kCoreOnly = {"AAMOPT_PLUGIN_PATH="};

/// A two-triangle quad whose material and object are named `name`.
std::string named_quad(const std::string& name) {
  aam::Document doc;
  aam::Material m;
  m.id = 0;
  m.name = name;
  m.class_name = "Standard";
  doc.materials.push_back(m);
  aam::Object o;
  o.name = name;
  o.material_id = 0;
  o.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  aam::Group g;
  g.triangles = {{{0, 1, 2}, 1}, {{0, 2, 3}, 1}};
  o.groups.push_back(g);
  doc.objects.push_back(o);
  return aam::write_string(doc);
}

/// An n x n grid of quads over a bump (2 n^2 triangles), one smoothing group.
std::string bump(int n, uint32_t mask = 1) {
  aam::Document doc;
  aam::Object o;
  o.name = "Bump";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      o.positions.push_back(
          {float(x), float(y), float(0.2 * std::exp(-8 * ((x - .5) * (x - .5) + (y - .5) * (y - .5))))});
    }
  aam::Group g;
  auto v = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // note: with mask 0 here, the lower triangle of every quad gets
      // smoothing group 1 and the upper one group 2: each edge (the
      // diagonal, and the quad edges, which join a lower to an upper
      // triangle) is a smoothing border, so every vertex is locked.
      g.triangles.push_back({{v(i, j), v(i + 1, j), v(i + 1, j + 1)}, mask != 0 ? mask : 1u});
      g.triangles.push_back({{v(i, j), v(i + 1, j + 1), v(i, j + 1)}, mask != 0 ? mask : 2u});
    }
  o.groups.push_back(g);
  doc.objects.push_back(o);
  return aam::write_string(doc);
}

TEST(CliHardening, InfoPrintsNamesWithoutTheirControlBytes) {
  TempDir dir;
  write_file(dir / "esc.aam", named_quad("evil\x1b[2J\x1b]0;title\x07name"));
  Outcome r = run({"info", dir / "esc.aam"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "no escape sequence reaches the terminal";
  EXPECT_EQ(r.out.find('\x07'), std::string::npos);
  EXPECT_NE(r.out.find("evil\\x1b[2J\\x1b]0;title\\x07name"), std::string::npos) << r.out;
  // Valid UTF-8 stays as it is.
  write_file(dir / "utf8.aam", named_quad("Stra\xc3\x9f"
                                          "e"));
  r = run({"info", dir / "utf8.aam"});
  EXPECT_NE(r.out.find("Stra\xc3\x9f"
                       "e"),
            std::string::npos)
      << r.out;
}

TEST(CliHardening, JsonOutputSurvivesBytesThatAreNotUtf8) {
  TempDir dir;
  // "Stra\xdfe" in Latin-1: the name validates, and --json must not fail on it.
  const std::string latin1 = dir / "caf\xe9.aam";
  write_file(latin1, named_quad("Stra\xdf"
                                "e"));
  Outcome v = run({"validate", latin1});
  EXPECT_EQ(v.code, 0) << describe(v);
  Outcome r = run({"info", "--json", latin1});
  ASSERT_EQ(r.code, 0) << describe(r);
  json j = json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["objects"][0]["name"], "Stra\xef\xbf\xbd"
                                     "e")
      << "the invalid byte is U+FFFD";
  // A report naming a Latin-1 file: written, with OUT, exit 0.
  r = run({"optimize", latin1, "-o", dir / "out.aam", "--json", dir / "r.json", "-q"}, kCoreOnly);
  EXPECT_EQ(r.code, 0) << describe(r);
  json report = json::parse(read_file(dir / "r.json"), nullptr, false);
  ASSERT_FALSE(report.is_discarded());
  EXPECT_EQ(report["input"]["file"], (dir / "caf") + "\xef\xbf\xbd.aam");
}

TEST(CliHardening, AnOutOfRangeNumberInAPipelineIsAUsageErrorWithItsPosition) {
  TempDir dir;
  write_file(dir / "p.json", "{\"schema\": \"aamopt-pipeline/1\",\n \"steps\": [{\"filter\": \"weld\",\n"
                             "   \"params\": {\"tolerance\": 1e999}}]}");
  write_file(dir / "in.aam", named_quad("q"));
  Outcome r = run({"run", dir / "p.json", dir / "in.aam", "-o", dir / "o.aam"}, kCoreOnly);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_NE(r.err.find(dir / "p.json:3:28: error: the number 1e999 is out of range"), std::string::npos)
      << r.err;
}

TEST(CliHardening, NaNIsNoHausdorffError) {
  TempDir dir;
  write_file(dir / "a.aam", named_quad("q"));
  Outcome r = run({"compare", dir / "a.aam", dir / "a.aam", "--hausdorff-error", "nan"});
  EXPECT_EQ(r.code, 2) << describe(r);
  r = run({"optimize", dir / "a.aam", "-o", dir / "o.aam", "--compare", "--hausdorff-error", "nan"},
          kCoreOnly);
  EXPECT_EQ(r.code, 2) << describe(r);
  r = run({"optimize", dir / "a.aam", "-o", dir / "o.aam", "--samples", "100"}, kCoreOnly);
  EXPECT_EQ(r.code, 2) << "--samples needs --compare: " << describe(r);
}

TEST(CliHardening, CompareInAChainIsBoundedAndTakesTheMeasuringOptions) {
  TempDir dir;
  write_file(dir / "in.aam", bump(12)); // 288 triangles
  Outcome r = run({"optimize", dir / "in.aam", "-o", dir / "o.aam", "--simplify", "0.5", "--compare",
                   "--samples", "1000", "--hausdorff-error", "0.002", "--json", dir / "r.json", "-q"},
                  kCoreOnly);
  ASSERT_EQ(r.code, 0) << describe(r);
  const json j = json::parse(read_file(dir / "r.json"));
  const json& c = j["levels"][0]["output"]["compare"];
  // About --samples quadrature points (the midpoint rule spreads them over
  // the triangles by area, at least one each).
  const double asked = c["distance"]["a_to_b"]["sample_count"].get<double>();
  EXPECT_GT(asked, 0.75 * 1000);
  EXPECT_LT(asked, 1.25 * 1000);
  // The diagonal of IN's box: the unit square, 0.2 high at most.
  const double diagonal = c["diagonal"].get<double>();
  EXPECT_GT(diagonal, std::sqrt(2.0));
  EXPECT_LT(diagonal, std::sqrt(2.0 + 0.2 * 0.2));
  // Without the options: the quick defaults (20,000 points).
  r = run({"optimize", dir / "in.aam", "-o", dir / "o.aam", "--simplify", "0.5", "--compare", "--json",
           dir / "r2.json", "-q"},
          kCoreOnly);
  ASSERT_EQ(r.code, 0) << describe(r);
  const double quick = json::parse(read_file(
      dir / "r2.json"))["levels"][0]["output"]["compare"]["distance"]["a_to_b"]["sample_count"]
                           .get<double>();
  EXPECT_GT(quick, 0.75 * 20000);
  EXPECT_LT(quick, 1.25 * 20000);
}

TEST(CliHardening, ALevelThatMissesItsTargetSaysWhyAndStrictTargetsFails) {
  TempDir dir;
  // Two smoothing groups in every quad (bump with mask 0): every edge is a
  // smoothing border, so with the open border locked too no collapse is
  // possible and every level keeps its 288 triangles.
  write_file(dir / "in.aam", bump(12, 0));
  Outcome r = run({"optimize", dir / "in.aam", "-o", dir / "o.aam", "--simplify", "0.5,0.25",
                   "--simplify-params", "lock_borders=true", "-q"},
                  kCoreOnly);
  ASSERT_EQ(r.code, 0) << describe(r);
  ASSERT_EQ(r.err_lines().size(), 2u) << describe(r);
  EXPECT_NE(r.err.find("warning: lod0: 288 triangles, 100 % above its target of 144: "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("warning: lod1: 288 triangles, 300 % above its target of 72: "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("keep_smoothing=false releases them"), std::string::npos) << r.err;
  const json levels = [&] {
    Outcome j = run({"optimize", dir / "in.aam", "-o", dir / "p.aam", "--simplify", "0.5",
                     "--simplify-params", "lock_borders=true", "--json", "-", "-q"},
                    kCoreOnly);
    return json::parse(j.out)["levels"];
  }();
  EXPECT_EQ(levels[0]["missed_target"], true);
  EXPECT_TRUE(levels[0]["limit"].is_string());
  // --strict-targets: exit 1, nothing written.
  r = run({"optimize", dir / "in.aam", "-o", dir / "s.aam", "--simplify", "0.5,0.25", "--simplify-params",
           "lock_borders=true", "--strict-targets"},
          kCoreOnly);
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_FALSE(fs::exists(dir / "s_lod0.aam"));
  // The same asset with smoothing released reaches its targets: no warning.
  r = run({"optimize", dir / "in.aam", "-o", dir / "k.aam", "--simplify", "0.5,0.25", "--simplify-params",
           "keep_smoothing=false", "--strict-targets", "-q"},
          kCoreOnly);
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliHardening, TheFacetedRealFilesSimplify) {
  AAM_REQUIRE_REAL_FILES();
  // Every face flat-shaded (mask 0): before edges between flat faces became
  // geometry, no vertex of these could move.
  TempDir dir;
  for (const char* name : {"shapes_streetlamp3.AAM", "shapes_Bench1.AAM"}) {
    const std::string in = *aam::testing::shared_dir() + "/data/aam-real/" + name;
    if (!fs::exists(in)) continue;
    SCOPED_TRACE(name);
    Outcome r = run({"optimize", in, "-o", dir / "o.aam", "--simplify", "0.25", "-q"}, kCoreOnly);
    ASSERT_EQ(r.code, 0) << describe(r);
    const size_t before = aam::read_file(in).document->triangle_count();
    const size_t after = aam::read_file(dir / "o.aam").document->triangle_count();
    EXPECT_LT(after, before / 2) << before << " -> " << after;
  }
}

TEST(CliHardening, InputsAreReadByTheirContentWhateverTheirExtension) {
  TempDir dir;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  write_file(dir / "quad.obj", obj);
  write_file(dir / "obj-named.aam", obj);
  write_file(dir / "aam-named.obj", named_quad("q"));
  for (const char* name : {"quad.obj", "obj-named.aam"}) {
    SCOPED_TRACE(name);
    Outcome r = run({"info", "--json", dir / name});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json j = json::parse(r.out);
    EXPECT_EQ(j["format"], "obj");
    EXPECT_EQ(j["totals"]["triangle_count"], 2) << "the quad as a fan of two";
  }
  Outcome r = run({"info", "--json", dir / "aam-named.obj"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(json::parse(r.out)["format"], "aam");
  // optimize and validate take them too.
  r = run({"optimize", dir / "obj-named.aam", "-o", dir / "o.aam", "-q"}, kCoreOnly);
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(aam::read_file(dir / "o.aam").document->triangle_count(), 2u);
  r = run({"validate", dir / "quad.obj"});
  EXPECT_EQ(r.code, 0) << describe(r);
  // A .3ds aamopt cannot read: invalid input (1), so a batch goes on.
  write_file(dir / "car.3ds", std::string("\x4d\x4d\x10\x00\x00\x00", 6));
  r = run({"convert", dir / "car.3ds", dir / "car.aam"});
  EXPECT_EQ(r.code, 1) << describe(r);
}

TEST(CliHardening, AnInvalidFaceIsAnErrorAtItsPlaceOrWithLenientACountedWarning) {
  TempDir dir;
  // Line 5, column 7: the index 9 of a file with 4 vertices.
  write_file(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 9\nf 1 2 3\nf 1 3 4\n");
  Outcome r = run({"convert", dir / "bad.obj", dir / "o.aam"});
  EXPECT_EQ(r.code, 1) << describe(r);
  ASSERT_EQ(r.err_lines().size(), 1u) << describe(r);
  EXPECT_EQ(r.err_lines()[0].rfind(dir / "bad.obj:5:7: error: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.aam"));
  r = run({"convert", dir / "bad.obj", dir / "o.aam", "--lenient", "-q"});
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_NE(r.err.find("warning: --lenient: 1 invalid face dropped; the first: "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bad.obj:5:7"), std::string::npos) << "where the first one was: " << r.err;
  EXPECT_EQ(aam::read_file(dir / "o.aam").document->triangle_count(), 2u);
}

TEST(CliHardening, SigtermLeavesNoTemporaryBehind) {
  // SIGTERM at many moments of a run that writes a few MB: whenever it
  // lands, the directory holds IN and, at most, a complete OUT.
  TempDir dir;
  write_file(dir / "in.aam", bump(300)); // 180,000 triangles
  const std::string program = aamopt();
  for (int delay_ms : {5, 20, 40, 60, 80, 100, 130, 160, 200, 250}) {
    const std::string out = dir / "o.aam";
    std::vector<std::string> args = {program, "optimize", dir / "in.aam", "-o", out, "-q", "--text"};
    std::vector<char*> argv;
    for (std::string& a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    for (const auto& e : fs::directory_iterator(dir.path())) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name == "in.aam" || name == "o.aam")
          << "left behind after SIGTERM at " << delay_ms << " ms: " << name;
    }
    if (fs::exists(out)) {
      EXPECT_TRUE(aam::read_file(out).ok()) << "a complete OUT or none";
    }
    fs::remove(out);
  }
}

} // namespace
