// The filter binding (aam/filter_binding.h): a filter declared once, its
// FilterInfo, unpacking and outputs produced from one table each; and plans
// (aam/host/plan.h) running an LOD chain of the core simplify filter.
#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>
#include <aam/host/pipeline.h>
#include <aam/host/plan.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace aam;

enum class Mode : uint8_t { Fast, Exact };

/// Every kind of member a table binds, with defaults that are not the
/// types' zero values, so a default read from anywhere else shows.
struct DemoOptions {
  bool flag = true;
  uint32_t count = 7;
  double ratio = 0.25;
  float tolerance = 1.5f;
  Mode mode = Mode::Exact;
  std::string label = "hello";
  std::string file = "a.png";
  Color tint{0.5f, 0.25f, 1.0f};
};

struct DemoReport {
  size_t done = 0;
  double error = 0;
};

Status run_demo(Document&, const DemoOptions& o, DemoReport* r, Progress*) {
  r->done = o.count;
  r->error = o.ratio;
  return Status::success();
}

std::string demo_summary(const DemoOptions& o, const DemoReport& r) {
  return std::to_string(r.done) + " done, " + o.label;
}

std::string count_rule(const DemoOptions& o) {
  return !o.flag && o.count == 0 ? "count 0 needs flag" : "";
}

OutputValue twice(const DemoReport& r) {
  return static_cast<int64_t>(2 * r.done);
}

const FilterBinding<DemoOptions, DemoReport>& demo() {
  static const FilterBinding<DemoOptions, DemoReport> filter{
      {"demo", "Demo", FilterCategory::Measure, "A filter for the binding test."},
      ParamTable<DemoOptions>()
          .flag("flag", &DemoOptions::flag, "Flag", "A bool.")
          .integer("count", &DemoOptions::count, "Count", "An unsigned count.", 0, 100)
          .number("ratio", &DemoOptions::ratio, "Ratio", "A double.", 0, 1)
          .percentage("tolerance", &DemoOptions::tolerance, "Tolerance", "A float percentage.", 0, 100)
          .choice("mode", &DemoOptions::mode, "Mode", "An enum.",
                  {{"fast", Mode::Fast}, {"exact", Mode::Exact}})
          .text("label", &DemoOptions::label, "Label", "Text.")
          .path("file", &DemoOptions::file, "File", "A path.")
          .color("tint", &DemoOptions::tint, "Tint", "A color.")
          .rule(count_rule),
      OutputTable<DemoReport>()
          .count("done", &DemoReport::done, "Items done.")
          .number("error", &DemoReport::error, "The error.")
          .computed("twice", "Twice done.", twice),
      run_demo,
      demo_summary};
  return filter;
}

TEST(FilterBinding, TheInfoComesFromTheTableAndTheDefaultsFromTheStruct) {
  const FilterInfo& info = demo().info();
  EXPECT_EQ(info.id, "demo");
  EXPECT_EQ(info.category, FilterCategory::Measure);
  ASSERT_EQ(info.params.size(), 8u);
  const struct {
    const char* name;
    ParamType type;
    ParamValue def;
  } want[] = {{"flag", ParamType::Bool, true},
              {"count", ParamType::Int, int64_t{7}},
              {"ratio", ParamType::Float, 0.25},
              {"tolerance", ParamType::Percentage, 1.5},
              {"mode", ParamType::Enum, std::string("exact")},
              {"label", ParamType::String, std::string("hello")},
              {"file", ParamType::FilePath, std::string("a.png")},
              {"tint", ParamType::Color, Color{0.5f, 0.25f, 1.0f}}};
  for (size_t i = 0; i < 8; ++i) {
    SCOPED_TRACE(want[i].name);
    EXPECT_EQ(info.params[i].name, want[i].name);
    EXPECT_EQ(info.params[i].type, want[i].type);
    EXPECT_EQ(param_value_text(info.params[i].default_value), param_value_text(want[i].def));
  }
  EXPECT_EQ(info.params[1].min, 0);
  EXPECT_EQ(info.params[1].max, 100);
  EXPECT_EQ(info.params[4].choices, (std::vector<std::string>{"fast", "exact"}));
  ASSERT_EQ(info.outputs.size(), 3u);
  EXPECT_EQ(info.outputs[2].name, "twice");
  EXPECT_EQ(info.outputs[2].help, "Twice done.");
}

TEST(FilterBinding, ApplyUnpacksEveryMemberAndReportsTheTable) {
  const FilterInfo& info = demo().info();
  ParamSet p = ParamSet::defaults(info);
  for (auto [name, text] : {std::pair{"flag", "false"},
                            {"count", "42"},
                            {"ratio", "0.75"},
                            {"tolerance", "3%"},
                            {"mode", "fast"},
                            {"label", "x y"},
                            {"file", "/tmp/b.png"},
                            {"tint", "#ff0000"}})
    ASSERT_EQ(p.set_text(info, name, text), "") << name;
  const DemoOptions o = demo().params().unpack(p);
  EXPECT_FALSE(o.flag);
  EXPECT_EQ(o.count, 42u);
  EXPECT_EQ(o.ratio, 0.75);
  EXPECT_EQ(o.tolerance, 3.0f);
  EXPECT_EQ(o.mode, Mode::Fast);
  EXPECT_EQ(o.label, "x y");
  EXPECT_EQ(o.file, "/tmp/b.png");
  EXPECT_EQ(o.tint.r, 1.0f);
  EXPECT_EQ(o.tint.g, 0.0f);

  Document doc;
  Progress progress;
  FilterResult r = demo().apply(doc, p, progress);
  ASSERT_TRUE(r.status.ok());
  ASSERT_EQ(r.outputs.size(), 3u);
  EXPECT_EQ(r.outputs[0].name, "done");
  EXPECT_EQ(std::get<int64_t>(r.outputs[0].value), 42);
  EXPECT_EQ(std::get<double>(r.outputs[1].value), 0.75);
  EXPECT_EQ(std::get<int64_t>(r.outputs[2].value), 84);
  EXPECT_EQ(r.summary, "42 done, x y");
}

TEST(FilterBinding, TheRuleAcrossParametersIsTheFiltersCheck) {
  const FilterInfo& info = demo().info();
  ParamSet p = ParamSet::defaults(info);
  EXPECT_EQ(demo().check(p), "");
  ASSERT_EQ(p.set_text(info, "count", "0"), "");
  EXPECT_EQ(demo().check(p), "") << "flag is still true";
  ASSERT_EQ(p.set_text(info, "flag", "false"), "");
  EXPECT_EQ(demo().check(p), "count 0 needs flag");
}

/// Defaults that break the filter's own rule: no user could run it unchanged.
struct BrokenOptions {
  int n = 0;
};
std::string never(const BrokenOptions&) {
  return "always wrong";
}
Status run_broken(Document&, const BrokenOptions&, DemoReport*, Progress*) {
  return Status::success();
}
std::string no_summary(const BrokenOptions&, const DemoReport&) {
  return {};
}

TEST(FilterBinding, TheRegistryRefusesDefaultsThatFailTheirOwnRule) {
  static const FilterBinding<BrokenOptions, DemoReport> broken{
      {"broken", "Broken", FilterCategory::Measure, "Its defaults fail its rule."},
      ParamTable<BrokenOptions>().integer("n", &BrokenOptions::n, "N", "A number.", 0, 9).rule(never),
      OutputTable<DemoReport>(),
      run_broken,
      no_summary};
  host::FilterRegistry registry;
  const std::string why = registry.add(&broken, "test", "");
  EXPECT_NE(why.find("its defaults fail its own parameter check (always wrong)"), std::string::npos) << why;
  EXPECT_EQ(registry.add(&demo(), "test", ""), "");
}

TEST(FilterBinding, TheCoreSimplifyRefusesAStepThatWouldNeverStop) {
  host::FilterRegistry registry;
  ASSERT_EQ(registry.add(&filters::simplify_filter(), "core", ""), "");
  std::string error;
  EXPECT_FALSE(host::parse_step("simplify:ratio=0", registry, &error));
  EXPECT_EQ(error,
            "simplify: nothing would stop it: ratio, target_triangles and max_error are all 0 (give at "
            "least one)");
  EXPECT_TRUE(host::parse_step("simplify:ratio=0,max_error=0.01", registry, &error)) << error;
}

// ---- plans ---------------------------------------------------------------------

/// An n x n grid of unit squares, two triangles each, over a bump (so every
/// collapse costs something), one object, one group, no material.
Document bump_grid(int n) {
  Document doc;
  Object o;
  o.name = "bump";
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      const float fx = float(x) / float(n), fy = float(y) / float(n);
      o.positions.push_back({fx, fy, 0.2f * std::sin(3.14159265f * fx) * std::sin(3.14159265f * fy)});
    }
  Group g;
  auto at = [n](int x, int y) { return static_cast<uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      g.triangles.push_back({{at(x, y), at(x + 1, y), at(x + 1, y + 1)}, 1});
      g.triangles.push_back({{at(x, y), at(x + 1, y + 1), at(x, y + 1)}, 1});
    }
  o.groups.push_back(std::move(g));
  doc.objects.push_back(std::move(o));
  return doc;
}

host::Step step_of(const host::FilterRegistry& registry, std::string_view text) {
  std::string error;
  std::optional<host::Step> s = host::parse_step(text, registry, &error);
  EXPECT_TRUE(s) << error;
  return s ? *s : host::Step{};
}

TEST(Plans, EachLevelIsReducedFromThePreviousOneAndFinishedOnItsOwnCopy) {
  host::FilterRegistry registry;
  for (const Filter* f : {&filters::weld_filter(), &filters::simplify_filter(), &filters::normals_filter()})
    ASSERT_EQ(registry.add(f, "core", ""), "");
  host::Plan plan;
  plan.steps = {step_of(registry, core_filters::kWeld)};
  plan.lod = host::LodChain{
      {0.5, 0.2}, step_of(registry, core_filters::kSimplify), {step_of(registry, core_filters::kNormals)}};
  const Document doc = bump_grid(20); // 800 triangles
  const size_t before = doc.triangle_count();
  host::PlanResult r = host::run_plan(doc, plan);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.chain_triangles, before);
  ASSERT_EQ(r.steps.size(), 1u);
  ASSERT_EQ(r.outputs.size(), 2u);
  // Targets round(0.5 * 800) and round(0.2 * 800), of the triangles entering the chain.
  EXPECT_EQ(r.outputs[0].target, 400u);
  EXPECT_EQ(r.outputs[1].target, 160u);
  for (const host::PlanOutput& out : r.outputs) {
    ASSERT_EQ(out.steps.size(), 2u);
    EXPECT_EQ(out.steps[0].filter, "simplify");
    EXPECT_EQ(out.steps[1].filter, "normals");
    EXPECT_LE(out.doc.triangle_count(), out.target);
    EXPECT_FALSE(out.doc.objects[0].normals.empty()) << "each level is finished";
  }
  // Level 1 starts from level 0's simplified triangles (its simplify sees
  // them as triangles_before), before level 0's normals.
  auto output = [](const host::StepRun& s, const char* name) {
    for (const FilterOutput& o : s.result.outputs)
      if (o.name == name) return std::get<int64_t>(o.value);
    return int64_t{-1};
  };
  EXPECT_EQ(output(r.outputs[1].steps[0], "triangles_before"),
            output(r.outputs[0].steps[0], "triangles_after"));
  EXPECT_TRUE(host::reported_error(r.outputs[1].steps, "simplify").has_value());
  // The plan is a pure function: again, the same documents.
  host::PlanResult again = host::run_plan(doc, plan);
  ASSERT_TRUE(again.status.ok());
  for (size_t i = 0; i < 2; ++i)
    EXPECT_EQ(again.outputs[i].doc, r.outputs[i].doc)
        << first_difference(again.outputs[i].doc, r.outputs[i].doc);
}

TEST(Plans, LodHelpers) {
  std::string error;
  EXPECT_EQ(host::parse_lod_ratios("0.5, 25%,0.1", &error), (std::vector<double>{0.5, 0.25, 0.1})) << error;
  EXPECT_FALSE(host::parse_lod_ratios("0.5,0.7", &error));
  EXPECT_FALSE(host::parse_lod_ratios("0", &error));
  EXPECT_FALSE(host::parse_lod_ratios("150%", &error));
  EXPECT_EQ(host::lod_file("a/b.v2/scene.AAM", 1), "a/b.v2/scene_lod1.AAM");
  EXPECT_EQ(host::lod_file("scene", 0), "scene_lod0.aam");
  EXPECT_EQ(host::lod_target(0.1, 4), 1u) << "at least one triangle";
  EXPECT_EQ(host::lod_target(0.25, 10), 3u) << "round(2.5) away from zero";
}

} // namespace
