// `aamopt bake`: the real binary. Every real exporter file bakes, validates
// strictly and keeps what it had; the render of the result shows the light;
// the filter is reachable from optimize, pipelines and `filters --json`;
// Ctrl-C writes nothing; bad lights are usage errors before IN is read.
#include "cli_run.h"
#include "test_paths.h"

#include <aam/aamio.h>
#include <aam/image/image.h>
#include <aam/queries.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <set>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

extern char** environ;

using namespace aam::testing;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::vector<std::string> kCoreOnly = {"AAMOPT_PLUGIN_PATH="};
constexpr int kDeadlineMs = 120000;

std::string sample(const std::string& name) {
  return data_dir() + "/" + name;
}

/// Every material at every depth, as id path and name.
void materials_of(const std::vector<aam::Material>& list, const std::string& prefix,
                  std::set<std::string>* out) {
  for (const aam::Material& m : list) {
    const std::string id = prefix + std::to_string(m.id);
    out->insert(id + " " + m.name.value_or(""));
    if (m.sub_materials) materials_of(*m.sub_materials, id + "/", out);
  }
}

aam::image::Image load_png(const std::string& path) {
  aam::image::Image img;
  const aam::Status s = aam::image::decode(read_file(path), path, &img);
  EXPECT_TRUE(s.ok()) << s.message;
  return img;
}

/// Fractions of the pixels that are not background (differ from the
/// top-left pixel) and are bright (> 0.6 of the brightest) or dark (< 0.3
/// of it), in luminance.
struct Spread {
  double bright = 0, dark = 0;
  size_t object = 0;
};
Spread spread(const aam::image::Image& img) {
  const float* bg = img.at(0, 0);
  std::vector<float> lum;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.at(x, y);
      if (p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2]) continue;
      lum.push_back(0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]);
    }
  Spread s;
  s.object = lum.size();
  if (lum.empty()) return s;
  const float top = *std::max_element(lum.begin(), lum.end());
  for (float l : lum) {
    s.bright += l > 0.6f * top;
    s.dark += l < 0.3f * top;
  }
  s.bright /= lum.size();
  s.dark /= lum.size();
  return s;
}

TEST(CliBake, EveryRealFileBakesValidatesAndKeepsWhatItHad) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& in : real_files()) {
    TempDir dir;
    const std::string out = dir / "lit.aam";
    Outcome r = run({"bake", in, "-o", out, "--resolution", "64", "--ao", "16", "--sun", "0.4,-0.6,0.7:0.8",
                     "--sky", "0.2,0.2,0.2", "--json", dir / "r.json", "-q"},
                    kCoreOnly, kDeadlineMs);
    ASSERT_EQ(r.code, 0) << in << "\n" << describe(r);
    EXPECT_EQ(run({"validate", "--strict", out}, kCoreOnly).code, 0) << in;
    const json report = json::parse(read_file(dir / "r.json"));
    EXPECT_EQ(report["schema"], "aamopt-bake/1");
    EXPECT_GE(report["bake"]["pages"].get<int>(), 1) << in;
    for (const json& f : report["output"]["files"])
      EXPECT_TRUE(fs::exists(f["file"].get<std::string>())) << f;

    auto before = aam::read_file(in), after = aam::read_file(out);
    ASSERT_TRUE(before.ok() && after.ok()) << in;
    const aam::Document& a = *before.document;
    const aam::Document& b = *after.document;
    std::set<std::string> ma, mb;
    materials_of(a.materials, "", &ma);
    materials_of(b.materials, "", &mb);
    for (const std::string& m : ma)
      EXPECT_TRUE(mb.count(m)) << in << ": material " << m << " is gone";
    ASSERT_EQ(a.objects.size(), b.objects.size()) << in;
    for (size_t i = 0; i < a.objects.size(); ++i) {
      const aam::Object& oa = a.objects[i];
      const aam::Object& ob = b.objects[i];
      EXPECT_EQ(oa.name, ob.name);
      EXPECT_EQ(oa.id, ob.id);
      EXPECT_EQ(oa.positions.size(), ob.positions.size());
      EXPECT_TRUE(std::equal(
          oa.positions.begin(), oa.positions.end(), ob.positions.begin(),
          [](const aam::Vec3& p, const aam::Vec3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; }))
          << in << ": object " << oa.name << " moved";
      ASSERT_EQ(oa.tracks.size(), ob.tracks.size()) << in;
      for (size_t t = 0; t < oa.tracks.size(); ++t) {
        EXPECT_EQ(oa.tracks[t].frames, ob.tracks[t].frames);
        EXPECT_EQ(oa.tracks[t].values, ob.tracks[t].values);
      }
      // The same triangles (an object on several pages has its groups
      // split by page, so compare them as a sorted list).
      auto triangles = [](const aam::Object& o) {
        std::vector<std::array<uint32_t, 4>> t;
        for (const aam::Group& g : o.groups)
          for (const aam::Triangle& tri : g.triangles)
            t.push_back({tri.v[0], tri.v[1], tri.v[2], tri.smoothing});
        std::sort(t.begin(), t.end());
        return t;
      };
      EXPECT_EQ(triangles(oa), triangles(ob)) << in << ": " << oa.name;
      for (const aam::Group& g : ob.groups) {
        // Every group now draws a lighting map through layer 1.
        const aam::Material* m = aam::group_material(b, ob, g);
        if (g.triangles.empty() || !m) continue;
        EXPECT_EQ(m->secondary.flag, aam::Flag::Yes) << in << ": " << ob.name;
        EXPECT_EQ(m->secondary.texture.channel.value_or(0), 5);
        EXPECT_GE(aam::layer_stream(b, ob, g, 1), 0) << in << ": " << ob.name;
      }
    }
  }
}

TEST(CliBake, TheRenderOfABakedSceneShowsLitAndShadowedRegions) {
  // The boxes of AAM.md's example: a box on a plate. Rendered with its
  // lighting map alone, the sunlit top and the shadow on the plate make
  // both bright and dark regions; with a head light (before) nearly all of
  // the plate is one brightness.
  TempDir dir;
  const std::string out = dir / "boxes.aam";
  Outcome r = run({"bake", sample("spec/boxes.aam"), "-o", out, "--resolution", "256", "--sun",
                   "-0.5,-0.3,0.8:1", "--sky", "0.1,0.1,0.1", "-q"},
                  kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  ASSERT_EQ(
      run({"render", out, "-o", dir / "lit.png", "--lightmap-only", "--size", "400x300", "-q"}, kCoreOnly)
          .code,
      0);
  const Spread lit = spread(load_png(dir / "lit.png"));
  EXPECT_GT(lit.object, 10000u);
  EXPECT_GT(lit.bright, 0.3) << "the sunlit surfaces";
  EXPECT_GT(lit.dark, 0.02) << "the shadow";
  // The same scene lit from the opposite side: a different picture.
  ASSERT_EQ(run({"bake", sample("spec/boxes.aam"), "-o", dir / "other.aam", "--resolution", "256", "--sun",
                 "0.5,0.3,0.8:1", "--sky", "0.1,0.1,0.1", "-q"},
                kCoreOnly, kDeadlineMs)
                .code,
            0);
  ASSERT_EQ(run({"render", dir / "other.aam", "-o", dir / "other.png", "--lightmap-only", "--size", "400x300",
                 "-q"},
                kCoreOnly)
                .code,
            0);
  const aam::image::Image a = load_png(dir / "lit.png"), b = load_png(dir / "other.png");
  size_t differ = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    differ += std::fabs(a.pixels[i] - b.pixels[i]) > 0.1f;
  EXPECT_GT(differ, a.pixels.size() / 50) << "the shadow moved with the sun";
}

TEST(CliBake, ReachableAsAFilterAndFromAPipeline) {
  TempDir dir;
  const std::string in = sample("spec/boxes.aam");
  Outcome r = run({"optimize", in, "-o", dir / "o.aam", "--filter", "bake:resolution=32,ao=8", "-q"},
                  kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  // Kept UVs: one page per material, named after OUT.
  EXPECT_TRUE(fs::exists(dir / "o_lm_m0.png"));
  EXPECT_TRUE(fs::exists(dir / "o_lm_m1.png"));
  write_file(dir / "p.json", R"({"schema": "aamopt-pipeline/1",
      "steps": [{"filter": "bake", "params": {"resolution": 32, "uv": "generate", "ao": 8}}]})");
  r = run({"run", dir / "p.json", in, "-o", dir / "p.aam", "--json", dir / "r.json", "-q"}, kCoreOnly,
          kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(dir / "p_lm0.png"));
  const json report = json::parse(read_file(dir / "r.json"));
  EXPECT_EQ(report["output"]["files"][0]["file"], dir / "p_lm0.png");
  // Generated: one page holding both boxes.
  const auto doc = aam::read_file(dir / "p.aam");
  ASSERT_TRUE(doc.ok());
  for (const aam::Material& m : doc.document->materials)
    if (m.secondary.flag == aam::Flag::Yes) {
      EXPECT_EQ(m.secondary.texture.file.value_or(""), "p_lm0.png");
    }
}

TEST(CliBake, FiltersJsonListsBakeWithEveryParameter) {
  Outcome r = run({"filters", "--json"}, kCoreOnly);
  ASSERT_EQ(r.code, 0) << describe(r);
  const json j = json::parse(r.out);
  const json* bake = nullptr;
  for (const json& f : j["filters"])
    if (f["id"] == "bake") bake = &f;
  ASSERT_NE(bake, nullptr) << r.out;
  EXPECT_EQ((*bake)["category"], "lighting");
  std::set<std::string> params;
  for (const json& p : (*bake)["params"])
    params.insert(p["name"].get<std::string>());
  // The issue's flags, each a parameter, and the two the host sets.
  for (const char* name :
       {"uv", "resolution", "texel_size", "sun", "point", "sky", "ao", "ao_distance", "bounces", "samples",
        "denoise", "exposure", "hdr", "lights", "output_name", "input_dir"})
    EXPECT_TRUE(params.count(name)) << name;
}

TEST(CliBake, BadLightsAreUsageErrorsBeforeAnythingIsRead) {
  TempDir dir;
  for (const std::vector<std::string>& flags : std::vector<std::vector<std::string>>{{"--sun", "0,0,0:1"},
                                                                                     {"--sun", "0,0,1"},
                                                                                     {"--point", "1,2:3"},
                                                                                     {"--sky", "1,1"},
                                                                                     {"--resolution", "8"}}) {
    std::vector<std::string> args = {"bake", dir / "missing.aam", "-o", dir / "o.aam"};
    args.insert(args.end(), flags.begin(), flags.end());
    Outcome r = run(args, kCoreOnly);
    EXPECT_EQ(r.code, 2) << flags[0] << " " << flags[1] << "\n" << describe(r);
    EXPECT_EQ(r.err.find("missing.aam"), std::string::npos) << "IN must not have been looked at: " << r.err;
  }
}

TEST(CliBake, CtrlCWritesNothingAndExits130) {
  TempDir dir;
  const std::string program = aamopt();
  const std::string out = dir / "o.aam";
  std::vector<std::string> args = {
      program, "bake", sample("samples/spot.aam"), "-o", out, "--resolution", "2048", "--ao", "256", "-q"};
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "nothing written";
}

} // namespace
