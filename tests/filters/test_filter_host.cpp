// The filter host: plugin search and loading (each refusal with its own
// message, the rest still loaded), the registry's order, steps parsed from
// `ID:key=value` text, pipeline files, the runner (failures, cancellation,
// SIGINT), the progress bar and the JSON shapes.
//
// The plugins are the test plugins of tests/plugins (built into
// test-plugins/, never next to aamopt), copied into fresh directories so
// each test controls exactly what a directory holds. Expected messages are
// spelled out from the values the test plugins were built with
// (AAM_FILTER_ABI_VERSION + 1, ...), not copied from the host's output.
#include "test_paths.h"

#include "core_filters.h"
#include "progress_bar.h"
#include <aam/host/filter_json.h>
#include <aam/host/pipeline.h>
#include <aam/host/plugin_loader.h>
#include <aam/host/run.h>

#include <aam/aamio.h>
#include <aam/filter.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdlib.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace aam;
using namespace aam::host;
using aam::cli::ProgressBar;

namespace {

const std::string kPlugins = AAM_TEST_PLUGIN_DIR;
const std::string kGood = kPlugins + "/good/aamopt_filter_testgood.so";
const std::string kMixed = kPlugins + "/mixed/aamopt_filter_testmixed.so";
std::string bad(const std::string& name) {
  return kPlugins + "/bad/aamopt_filter_" + name + ".so";
}

// The filters of the good test plugin, sorted by id.
const std::vector<std::string> kGoodIds = {"test_break",    "test_fail",  "test_interrupt", "test_params",
                                           "test_progress", "test_throw", "test_translate"};

class TempDir {
public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "aam-host-test-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

private:
  fs::path path_;
};

/// Copies `from` to `dir/name` (a fresh inode: the dynamic loader treats it
/// as another library).
std::string copy(const std::string& from, const TempDir& dir, const std::string& name) {
  std::string to = dir / name;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  return to;
}

std::vector<std::string> ids(const FilterRegistry& registry) {
  std::vector<std::string> out;
  for (const RegisteredFilter& f : registry.filters())
    out.push_back(f.info().id);
  return out;
}

struct Loaded {
  FilterRegistry registry;
  std::vector<LoadMessage> messages;
};

Loaded load(const std::vector<std::string>& dirs) {
  Loaded l;
  std::vector<PluginDirectory> d;
  for (const std::string& s : dirs)
    d.push_back({s, true});
  load_plugins(d, l.registry, l.messages);
  return l;
}

std::string all_messages(const std::vector<LoadMessage>& messages) {
  std::string s;
  for (const LoadMessage& m : messages)
    s += m.format() + "\n";
  return s;
}

/// The messages about one file.
std::vector<std::string> messages_for(const std::vector<LoadMessage>& messages, const std::string& path) {
  std::vector<std::string> out;
  for (const LoadMessage& m : messages)
    if (m.path == path) out.push_back(m.message);
  return out;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string version_text(uint32_t v) {
  return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
}

// ---- loading -----------------------------------------------------------------

TEST(PluginLoading, AGoodPluginRegistersItsFiltersSortedById) {
  TempDir dir;
  std::string path = copy(kGood, dir, "aamopt_filter_testgood.so");
  Loaded l = load({dir.str()});
  EXPECT_TRUE(l.messages.empty()) << all_messages(l.messages);
  // The plugin lists them out of order (translate first); the registry sorts.
  EXPECT_EQ(ids(l.registry), kGoodIds);
  const RegisteredFilter* f = l.registry.find("test_translate");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->plugin, "testgood");
  EXPECT_EQ(f->path, path);
  EXPECT_EQ(l.registry.find("test_nope"), nullptr);
  ASSERT_EQ(l.registry.plugins().size(), 1u);
  EXPECT_EQ(l.registry.plugins()[0].name, "testgood");
  EXPECT_EQ(l.registry.plugins()[0].filter_count, kGoodIds.size());
}

TEST(PluginLoading, EachBrokenLibraryGetsItsOwnMessageAndTheRestLoads) {
  TempDir dir;
  std::string good = copy(kGood, dir, "aamopt_filter_testgood.so");
  std::vector<std::string> names = {"badabi", "badversion", "badflags", "badsize", "nosymbol", "nulltable"};
  for (const std::string& n : names)
    copy(bad(n), dir, "aamopt_filter_" + n + ".so");
  std::string junk = dir / "aamopt_filter_junk.so";
  std::ofstream(junk) << "this is not an ELF file\n";
  // Not plugin names: never opened, so no message even though they are junk.
  for (const char* other : {"libaamopt_filter_x.so", "aamopt_filter_x.so.1", "other.so", "aamopt_filter_.so"})
    std::ofstream(dir / other) << "junk\n";
  fs::create_directory(dir / "aamopt_filter_dir.so");

  Loaded l = load({dir.str()});
  EXPECT_EQ(ids(l.registry), kGoodIds);
  EXPECT_EQ(l.registry.find("bad_plugin_filter"), nullptr);
  EXPECT_TRUE(messages_for(l.messages, good).empty());
  EXPECT_EQ(l.messages.size(), names.size() + 1) << all_messages(l.messages);

  auto only = [&](const std::string& name) {
    std::vector<std::string> m = messages_for(l.messages, dir / ("aamopt_filter_" + name + ".so"));
    EXPECT_EQ(m.size(), 1u) << name << "\n" << all_messages(l.messages);
    return m.empty() ? std::string() : m[0];
  };
  std::string m = only("badabi");
  EXPECT_TRUE(contains(m, "filter ABI version " + std::to_string(AAM_FILTER_ABI_VERSION + 1))) << m;
  EXPECT_TRUE(contains(m, "this aamopt uses version " + std::to_string(AAM_FILTER_ABI_VERSION))) << m;
  EXPECT_TRUE(contains(m, "not loaded")) << m;

  m = only("badversion");
  EXPECT_TRUE(contains(m, "aamio " + version_text(AAMIO_VERSION_NUMBER + 100))) << m;
  EXPECT_TRUE(contains(m, "this aamopt uses aamio " + version_text(AAMIO_VERSION_NUMBER))) << m;
  EXPECT_TRUE(contains(m, "major.minor")) << m;

  m = only("badflags");
  char plugin_flags[16], host_flags[16];
  std::snprintf(plugin_flags, sizeof plugin_flags, "0x%x", build_flags() ^ 4u);
  std::snprintf(host_flags, sizeof host_flags, "0x%x", build_flags());
  EXPECT_TRUE(contains(m, std::string("build flags ") + plugin_flags)) << m;
  EXPECT_TRUE(contains(m, std::string("this aamopt with ") + host_flags)) << m;
  EXPECT_TRUE(contains(m, "_GLIBCXX_DEBUG")) << m; // the differing bit, in words

  m = only("badsize");
  EXPECT_TRUE(contains(m, "sizeof(aam::Document) is " + std::to_string(sizeof(Document) + 8) +
                              " in the plugin, " + std::to_string(sizeof(Document)) + " in this aamopt"))
      << m;

  m = only("nosymbol");
  EXPECT_TRUE(contains(m, std::string("no ") + AAM_PLUGIN_ENTRY_SYMBOL + " symbol")) << m;
  m = only("nulltable");
  EXPECT_TRUE(contains(m, "returned no table")) << m;
  m = only("junk");
  EXPECT_EQ(m.rfind("cannot load: ", 0), 0u) << m;
  // The loader's reason follows, without the path repeated.
  EXPECT_FALSE(contains(m, junk)) << m;

  for (const LoadMessage& msg : l.messages) {
    EXPECT_EQ(msg.message.find('\n'), std::string::npos) << "not one line: " << msg.message;
    EXPECT_EQ(msg.format(), msg.path + ": warning: " + msg.message);
  }
}

TEST(PluginLoading, AbiVersionIsCheckedBeforeEverythingElse) {
  aam_plugin_v1 t = {AAM_FILTER_ABI_VERSION + 7, 0, 0, 0, "x", 0, nullptr};
  std::string m = check_plugin(t);
  // Every other field is wrong too, but with another ABI none can be trusted.
  EXPECT_TRUE(contains(m, "filter ABI version " + std::to_string(AAM_FILTER_ABI_VERSION + 7))) << m;
  EXPECT_FALSE(contains(m, "built against aamio")) << m;
  EXPECT_FALSE(contains(m, "flags")) << m;

  t = {AAM_FILTER_ABI_VERSION,
       AAMIO_VERSION_NUMBER,
       build_flags(),
       static_cast<uint32_t>(sizeof(Document)),
       "x",
       0,
       nullptr};
  EXPECT_EQ(check_plugin(t), "");
  // A different patch version is fine: only major.minor must match.
  t.aamio_version = AAMIO_VERSION_NUMBER + 1;
  EXPECT_EQ(check_plugin(t), "");
  t.aamio_version = AAMIO_VERSION_NUMBER + 10000; // next major
  EXPECT_TRUE(contains(check_plugin(t), "aamio " + version_text(AAMIO_VERSION_NUMBER + 10000)));
  t.aamio_version = AAMIO_VERSION_NUMBER;
  t.filter_count = 2; // but no array
  EXPECT_TRUE(contains(check_plugin(t), "announces 2 filters but has no filter array")) << check_plugin(t);
}

TEST(PluginLoading, BadEntriesOfAnAcceptedTableAreSkippedOneByOne) {
  TempDir dir;
  std::string path = copy(kMixed, dir, "aamopt_filter_testmixed.so");
  Loaded l = load({dir.str()});
  EXPECT_EQ(ids(l.registry), std::vector<std::string>{"mixed_ok"});
  std::vector<std::string> m = messages_for(l.messages, path);
  ASSERT_EQ(m.size(), 4u) << all_messages(l.messages);
  // In table order: the bad id, the null entry (index 1), the bad default, x twice.
  EXPECT_TRUE(contains(m[0], "filter id 'Mixed Bad' is not snake_case")) << m[0];
  EXPECT_TRUE(contains(m[1], "entry 1 of its filter table is null")) << m[1];
  EXPECT_TRUE(contains(m[2], "filter 'mixed_bad_default': parameter 'x': its default is refused")) << m[2];
  EXPECT_TRUE(contains(m[2], "must be in 0..2, got 5")) << m[2];
  EXPECT_TRUE(contains(m[3], "filter 'mixed_twice': parameter 'x' is declared twice")) << m[3];
  ASSERT_EQ(l.registry.plugins().size(), 1u);
  EXPECT_EQ(l.registry.plugins()[0].filter_count, 1u);
}

TEST(PluginLoading, TheFirstOfTwoFiltersWithOneIdWinsAcrossDirectories) {
  TempDir first, second;
  std::string a = copy(kGood, first, "aamopt_filter_testgood.so");
  std::string b = copy(kGood, second, "aamopt_filter_testgood.so");
  Loaded l = load({first.str(), second.str()});
  EXPECT_EQ(ids(l.registry), kGoodIds);
  for (const RegisteredFilter& f : l.registry.filters())
    EXPECT_EQ(f.path, a) << f.info().id;
  std::vector<std::string> m = messages_for(l.messages, b);
  ASSERT_EQ(m.size(), kGoodIds.size()) << all_messages(l.messages);
  EXPECT_TRUE(messages_for(l.messages, a).empty());
  // One message per filter, naming the winner.
  for (const std::string& id : kGoodIds) {
    std::string want = "filter '" + id + "' ignored: already provided by plugin 'testgood' (" + a + ")";
    EXPECT_EQ(std::count(m.begin(), m.end(), want), 1) << want << "\n" << all_messages(l.messages);
  }
  // Reversed directory order: the other copy wins.
  Loaded r = load({second.str(), first.str()});
  EXPECT_EQ(r.registry.find("test_params")->path, b);
}

TEST(PluginLoading, WithinADirectoryFilesLoadInNameOrder) {
  TempDir dir;
  // Created z first, so neither creation order nor (likely) the directory's
  // listing order gives the expected winner by accident.
  std::string z = copy(kGood, dir, "aamopt_filter_z.so");
  std::string a = copy(kGood, dir, "aamopt_filter_a.so");
  std::string m = copy(kGood, dir, "aamopt_filter_m.so");
  Loaded l = load({dir.str()});
  EXPECT_EQ(l.registry.find("test_translate")->path, a);
  EXPECT_EQ(messages_for(l.messages, m).size(), kGoodIds.size());
  EXPECT_EQ(messages_for(l.messages, z).size(), kGoodIds.size());
  // And the messages come in load order: every one of m's before z's.
  auto first_z =
      std::find_if(l.messages.begin(), l.messages.end(), [&](const LoadMessage& x) { return x.path == z; });
  auto last_m =
      std::find_if(l.messages.rbegin(), l.messages.rend(), [&](const LoadMessage& x) { return x.path == m; });
  EXPECT_LT(last_m.base() - l.messages.begin(), first_z - l.messages.begin() + 1);
}

TEST(PluginLoading, TheRegistryOrderDoesNotDependOnLoadOrder) {
  TempDir d1, d2;
  copy(kGood, d1, "aamopt_filter_testgood.so");
  copy(kMixed, d2, "aamopt_filter_testmixed.so");
  Loaded x = load({d1.str(), d2.str()});
  Loaded y = load({d2.str(), d1.str()});
  std::vector<std::string> expected = kGoodIds;
  expected.insert(expected.begin(), "mixed_ok"); // 'm' < 't'
  EXPECT_EQ(ids(x.registry), expected);
  EXPECT_EQ(ids(y.registry), expected);
}

TEST(PluginLoading, TheSameDirectoryOrLibraryIsLoadedOnce) {
  TempDir dir;
  copy(kGood, dir, "aamopt_filter_testgood.so");
  fs::create_symlink(dir / "aamopt_filter_testgood.so", dir / "aamopt_filter_zlink.so");
  // One directory under three spellings.
  std::string env =
      dir.str() + ":" + dir.str() + "/:" + dir.str() + "/../" + fs::path(dir.str()).filename().string();
  std::vector<PluginDirectory> dirs = plugin_directories("", env.c_str());
  EXPECT_EQ(dirs.size(), 1u);
  FilterRegistry registry;
  std::vector<LoadMessage> messages;
  load_plugins(dirs, registry, messages);
  EXPECT_TRUE(messages.empty()) << all_messages(messages); // the symbolic link was not loaded again
  EXPECT_EQ(ids(registry), kGoodIds);
}

TEST(PluginLoading, SearchPathOrder) {
  std::vector<PluginDirectory> d = plugin_directories("/opt/aam/bin", "/p/one::/p/two:");
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].path, "/opt/aam/bin");
  EXPECT_FALSE(d[0].from_env);
  EXPECT_EQ(d[1].path, (fs::path("/opt/aam/bin") / installed_plugin_subdir()).lexically_normal().string());
  EXPECT_FALSE(d[1].from_env);
  EXPECT_EQ(d[2].path, "/p/one");
  EXPECT_TRUE(d[2].from_env);
  EXPECT_EQ(d[3].path, "/p/two");
  // The installed layout: bin/aamopt finds lib.../aamopt.
  std::string sub = installed_plugin_subdir();
  EXPECT_EQ(sub.rfind("../", 0), 0u) << sub;
  EXPECT_EQ(fs::path(sub).filename(), "aamopt") << sub;
  EXPECT_EQ(plugin_directories("/opt/aam/bin", nullptr).size(), 2u);
  // This test's own directory, from /proc/self/exe: the build root.
  EXPECT_EQ(fs::weakly_canonical(executable_directory()), fs::weakly_canonical(aam::testing::binary_dir()));
}

TEST(PluginLoading, MissingDirectoriesAreReportedOnlyWhenNamedInTheEnvironment) {
  TempDir dir;
  FilterRegistry registry;
  std::vector<LoadMessage> messages;
  load_plugins({{dir / "absent-installed", false}, {dir / "absent-env", true}}, registry, messages);
  ASSERT_EQ(messages.size(), 1u) << all_messages(messages);
  EXPECT_EQ(messages[0].path, dir / "absent-env");
  EXPECT_TRUE(contains(messages[0].message, "AAMOPT_PLUGIN_PATH")) << messages[0].message;
}

TEST(PluginLoading, TheCoreFiltersPassTheRegistrysChecks) {
  // Linked directly (aam_filters): each registration is accepted as is.
  FilterRegistry registry;
  for (const Filter* f : {&filters::cleanup_filter(), &filters::weld_filter(), &filters::compact_filter(),
                          &filters::normals_filter(), &filters::split_filter(), &filters::reorder_filter(),
                          &filters::simplify_filter()})
    EXPECT_EQ(registry.add(f, "core", ""), "") << f->info().id;
  EXPECT_EQ(ids(registry), (std::vector<std::string>{"cleanup", "compact", "normals", "reorder", "simplify",
                                                     "split", "weld"}));
}

TEST(PluginLoading, TheBuildRootHoldsExactlyTheCorePlugin) {
  // What aamopt loads first: the directory it sits in. Test plugins must
  // never land there, or every aamopt run would warn about them.
  Loaded l = load({aam::testing::binary_dir()});
  EXPECT_TRUE(l.messages.empty()) << all_messages(l.messages);
  EXPECT_EQ(ids(l.registry), (std::vector<std::string>{"bake", "cleanup", "compact", "normals", "reorder",
                                                       "simplify", "split", "weld"}));
  ASSERT_EQ(l.registry.plugins().size(), 1u);
  EXPECT_EQ(l.registry.plugins()[0].name, "core");
  EXPECT_EQ(fs::path(l.registry.plugins()[0].path).filename(), "aamopt_filter_core.so");
}

// ---- steps from text -----------------------------------------------------------

class WithGoodPlugin : public ::testing::Test {
protected:
  void SetUp() override {
    copy(kGood, dir_, "aamopt_filter_testgood.so");
    load_plugins({{dir_.str(), true}}, registry_, messages_);
    ASSERT_TRUE(messages_.empty()) << all_messages(messages_);
  }
  std::optional<Step> step(const std::string& text) {
    error_.clear();
    return parse_step(text, registry_, &error_);
  }
  /// The error for `text`, which must not parse.
  std::string error_of(const std::string& text) {
    std::optional<Step> s = step(text);
    EXPECT_FALSE(s.has_value()) << text;
    return error_;
  }

  TempDir dir_;
  FilterRegistry registry_;
  std::vector<LoadMessage> messages_;
  std::string error_;
};

TEST_F(WithGoodPlugin, AnIdAloneGivesTheDefaults) {
  std::optional<Step> s = step("test_params");
  ASSERT_TRUE(s) << error_;
  EXPECT_EQ(s->info().id, "test_params");
  EXPECT_EQ(s->plugin, "testgood");
  EXPECT_EQ(s->params.get_bool("flag"), false);
  EXPECT_EQ(s->params.get_int("count"), 3);
  EXPECT_EQ(s->params.get_float("ratio"), 0.5);
  EXPECT_EQ(s->params.get_string("mode"), "fast");
  EXPECT_EQ(s->params.values().size(), 8u);
}

TEST_F(WithGoodPlugin, EveryTypeParsesFromText) {
  std::optional<Step> s = step("test_params:flag=true,count=7,ratio=0.25,tolerance=2.5%,mode=exact,"
                               "label=hello world,tint=1,0.5,0,file=/tmp/a b.png");
  ASSERT_TRUE(s) << error_;
  const ParamSet& p = s->params;
  EXPECT_EQ(p.get_bool("flag"), true);
  EXPECT_EQ(p.get_int("count"), 7);
  EXPECT_EQ(p.get_float("ratio"), 0.25);
  EXPECT_EQ(p.get_float("tolerance"), 2.5);
  EXPECT_EQ(p.get_string("mode"), "exact");
  EXPECT_EQ(p.get_string("label"), "hello world");
  Color c = p.get_color("tint");
  EXPECT_EQ(c.r, 1.0f);
  EXPECT_EQ(c.g, 0.5f);
  EXPECT_EQ(c.b, 0.0f);
  EXPECT_EQ(p.get_string("file"), "/tmp/a b.png");

  // Spaces around keys and values; the other spellings of bool; #rrggbb;
  // a percentage without '%'; '+' signs.
  s = step("test_params: flag = yes , count=+2, tolerance=4, tint=#ff8000");
  ASSERT_TRUE(s) << error_;
  EXPECT_EQ(s->params.get_bool("flag"), true);
  EXPECT_EQ(s->params.get_int("count"), 2);
  EXPECT_EQ(s->params.get_float("tolerance"), 4.0);
  EXPECT_EQ(s->params.get_color("tint").g, 128.0f / 255.0f);
  for (const char* no : {"false", "0", "no", "off"}) {
    s = step(std::string("test_params:flag=") + no);
    ASSERT_TRUE(s) << no << ": " << error_;
    EXPECT_FALSE(s->params.get_bool("flag")) << no;
  }
  // Unset parameters keep their defaults.
  s = step("test_params:count=9");
  ASSERT_TRUE(s) << error_;
  EXPECT_EQ(s->params.get_float("ratio"), 0.5);
  EXPECT_EQ(s->params.get_string("mode"), "fast");
}

TEST_F(WithGoodPlugin, BadValuesGiveMessagesNamingFilterAndParameter) {
  EXPECT_EQ(error_of("test_params:count=11"), "test_params: count must be in 1..10, got 11");
  EXPECT_EQ(error_of("test_params:count=0"), "test_params: count must be in 1..10, got 0");
  EXPECT_EQ(error_of("test_params:count=2.5"), "test_params: count takes an integer, got '2.5'");
  EXPECT_EQ(error_of("test_params:ratio=abc"), "test_params: ratio takes a number, got 'abc'");
  EXPECT_EQ(error_of("test_params:ratio=1.5"), "test_params: ratio must be in 0..1, got 1.5");
  EXPECT_EQ(error_of("test_params:ratio=nan"), "test_params: ratio takes a number, got 'nan'");
  EXPECT_EQ(error_of("test_params:tolerance=101%"), "test_params: tolerance must be in 0..100, got 101");
  EXPECT_EQ(error_of("test_params:mode=slow"), "test_params: mode must be one of fast, exact, got 'slow'");
  EXPECT_EQ(error_of("test_params:flag=maybe"), "test_params: flag takes true or false, got 'maybe'");
  EXPECT_EQ(error_of("test_params:tint=1,2,0"), "test_params: tint components must be in 0..1");
  EXPECT_EQ(error_of("test_params:tint=1,0"), "test_params: tint takes r,g,b or #rrggbb, got '1,0'");
  EXPECT_EQ(
      error_of("test_params:nosuch=1"),
      "test_params: no parameter 'nosuch' (it has flag, count, ratio, tolerance, mode, label, tint, file)");
  EXPECT_EQ(error_of("test_progress:x=1"), "test_progress: no parameter 'x' (it has none)");
  EXPECT_EQ(error_of("test_params:count=1,count=2"), "test_params: count is given twice");
  EXPECT_EQ(error_of("test_params:oops"), "test_params: expected key=value after 'test_params:', got 'oops'");
  EXPECT_EQ(error_of("test_params:=3"), "test_params: expected a parameter name before '='");
  EXPECT_EQ(error_of(":count=1"), "expected a filter id before ':', got ':count=1'");
  std::string m = error_of("test_parms:count=1");
  EXPECT_EQ(m.rfind("no filter 'test_parms' (loaded: test_break, test_fail, ", 0), 0u) << m;
}

// ---- pipelines ------------------------------------------------------------------

class Pipelines : public WithGoodPlugin {
protected:
  /// The error of a pipeline that must not parse.
  PipelineError error_of_pipeline(const std::string& text) {
    PipelineError e;
    std::optional<Pipeline> p = parse_pipeline(text, registry_, &e);
    EXPECT_FALSE(p.has_value()) << text;
    return e;
  }
  std::string message_of(const std::string& text) { return error_of_pipeline(text).message; }
  /// A pipeline with one step `step` (a JSON object's text).
  static std::string one_step(const std::string& step) {
    return R"({"schema": "aamopt-pipeline/1", "steps": [)" + step + "]}";
  }
};

TEST_F(Pipelines, AFullPipelineParses) {
  const std::string text = R"({
    // comments are allowed
    "schema": "aamopt-pipeline/1",
    "description": "for the test",
    "steps": [
      {"filter": "test_translate", "params": {"dx": 2}},
      {"filter": "test_params", "params": {"flag": true, "count": 4, "ratio": 0.125, "tolerance": 3,
                                           "mode": "exact", "label": "x", "tint": [0, 0.5, 1], "file": "a.png"}},
      {"filter": "test_translate"}
    ],
    "output": {"encoding": "text", "line_end": "lf", "precision": 4}
  })";
  PipelineError e;
  std::optional<Pipeline> p = parse_pipeline(text, registry_, &e);
  ASSERT_TRUE(p) << e.line << ":" << e.column << ": " << e.message;
  ASSERT_EQ(p->steps.size(), 3u);
  EXPECT_EQ(p->steps[0].info().id, "test_translate");
  EXPECT_EQ(p->steps[0].params.get_float("dx"), 2.0); // an integer JSON number is a fine float
  const ParamSet& q = p->steps[1].params;
  EXPECT_EQ(q.get_bool("flag"), true);
  EXPECT_EQ(q.get_int("count"), 4);
  EXPECT_EQ(q.get_float("ratio"), 0.125);
  EXPECT_EQ(q.get_float("tolerance"), 3.0);
  EXPECT_EQ(q.get_string("mode"), "exact");
  EXPECT_EQ(q.get_string("label"), "x");
  EXPECT_EQ(q.get_color("tint").b, 1.0f);
  EXPECT_EQ(q.get_string("file"), "a.png");
  EXPECT_EQ(p->steps[2].params.get_float("dx"), 1.0); // the default
  EXPECT_EQ(p->output.encoding, Encoding::Text);
  EXPECT_EQ(p->output.line_end, LineEnd::Lf);
  EXPECT_EQ(p->output.precision, 4);

  // Without "output" nothing is decided.
  std::optional<Pipeline> bare = parse_pipeline(one_step(R"({"filter": "test_fail"})"), registry_, &e);
  ASSERT_TRUE(bare) << e.message;
  EXPECT_FALSE(bare->output.encoding || bare->output.line_end || bare->output.precision);
}

TEST_F(Pipelines, SyntaxErrorsHaveALineAndColumn) {
  // Line 4 is `    {"filter": "test_translate",}`: the '}' after the comma
  // (column 33) is where an object key was expected.
  PipelineError e = error_of_pipeline("{\n  \"schema\": \"aamopt-pipeline/1\",\n  \"steps\": [\n"
                                      "    {\"filter\": \"test_translate\",}\n  ]\n}\n");
  EXPECT_EQ(e.line, 4u) << e.message;
  EXPECT_EQ(e.column, 33u) << e.message;
  EXPECT_TRUE(contains(e.message, "object key")) << e.message;
  EXPECT_FALSE(contains(e.message, "json.exception")) << e.message;
  e = error_of_pipeline("");
  EXPECT_EQ(e.line, 1u);
  e = error_of_pipeline("{\"schema\": \"aamopt-pipeline/1\"");
  EXPECT_EQ(e.line, 1u);
  EXPECT_EQ(e.column, 31u) << e.message; // the end of the text, where '}' was due
}

TEST_F(Pipelines, StructureErrorsNameTheKey) {
  EXPECT_EQ(message_of("[]"), "expected a JSON object, got array");
  EXPECT_EQ(message_of(R"({"steps": []})"), "missing \"schema\": \"aamopt-pipeline/1\"");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/2", "steps": []})"),
            "schema \"aamopt-pipeline/2\" is not supported; this aamopt reads \"aamopt-pipeline/1\"");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/1", "stpes": []})"),
            "unknown key 'stpes' (expected schema, description, steps, lod, output)");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/1"})"),
            "missing \"steps\": [{\"filter\": ID, \"params\": {...}}, ...]");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/1", "steps": {}})"),
            "steps: expected an array, got object");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/1", "steps": []})"),
            "steps: empty (a pipeline runs at least one filter, or has an LOD chain)");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/1", "description": 3, "steps": []})"),
            "description: expected a string, got number");
  EXPECT_EQ(message_of(one_step(R"("test_fail")")),
            "steps[0]: expected an object {\"filter\": ID, \"params\": {...}}, got string");
  EXPECT_EQ(message_of(one_step(R"({"params": {}})")), "steps[0]: missing \"filter\"");
  EXPECT_EQ(message_of(one_step(R"({"filter": 3})")),
            "steps[0]: filter: expected a filter id string, got number");
  EXPECT_EQ(message_of(one_step(R"({"filter": "test_fail", "param": {}})")),
            "steps[0]: unknown key 'param' (expected filter, params)");
  EXPECT_EQ(message_of(one_step(R"({"filter": "test_fail"}, {"filter": "nope"})"))
                .rfind("steps[1]: no filter 'nope' (loaded: test_break, ", 0),
            0u);
  EXPECT_EQ(message_of(one_step(R"({"filter": "test_params", "params": []})")),
            "steps[0]: test_params: params: expected an object, got array");
  EXPECT_EQ(message_of(R"({"schema": "aamopt-pipeline/1", "schema": "aamopt-pipeline/1", "steps": []})"),
            "key 'schema' appears twice in one object");
  EXPECT_EQ(message_of(one_step(R"({"filter": "test_translate", "params": {"dx": 1, "dx": 2}})")),
            "key 'dx' appears twice in one object");
}

TEST_F(Pipelines, ParameterErrorsNameTheStepAndKey) {
  auto params = [&](const std::string& p) {
    return message_of(one_step(R"({"filter": "test_fail"}, {"filter": "test_params", "params": )" + p + "}"));
  };
  EXPECT_EQ(params(R"({"nosuch": 1})"), "steps[1]: test_params: no parameter 'nosuch' (it has flag, count, "
                                        "ratio, tolerance, mode, label, tint, "
                                        "file)");
  // Types: only the natural JSON type is taken.
  EXPECT_EQ(params(R"({"flag": 1})"), "steps[1]: test_params: flag takes true or false, got a number");
  EXPECT_EQ(params(R"({"flag": "true"})"), "steps[1]: test_params: flag takes true or false, got a string");
  EXPECT_EQ(params(R"({"count": 2.5})"), "steps[1]: test_params: count takes an integer, got a number");
  EXPECT_EQ(params(R"({"count": "3"})"), "steps[1]: test_params: count takes an integer, got a string");
  EXPECT_EQ(params(R"({"ratio": "0.5"})"), "steps[1]: test_params: ratio takes a number, got a string");
  EXPECT_EQ(params(R"({"ratio": null})"), "steps[1]: test_params: ratio takes a number, got null");
  EXPECT_EQ(params(R"({"mode": 1})"),
            "steps[1]: test_params: mode takes one of its choices as a string, got a number");
  EXPECT_EQ(params(R"({"label": false})"), "steps[1]: test_params: label takes a string, got a boolean");
  EXPECT_EQ(params(R"({"tint": [1, 0]})"),
            "steps[1]: test_params: tint takes [r, g, b] (three numbers in 0..1), got a array");
  EXPECT_EQ(params(R"({"tint": "#ff0000"})"),
            "steps[1]: test_params: tint takes [r, g, b] (three numbers in 0..1), got a string");
  // Ranges and choices, through ParamSet::set.
  EXPECT_EQ(params(R"({"count": 11})"), "steps[1]: test_params: count must be in 1..10, got 11");
  EXPECT_EQ(params(R"({"count": -1})"), "steps[1]: test_params: count must be in 1..10, got -1");
  EXPECT_EQ(params(R"({"tolerance": 150})"), "steps[1]: test_params: tolerance must be in 0..100, got 150");
  EXPECT_EQ(params(R"({"mode": "slow"})"),
            "steps[1]: test_params: mode must be one of fast, exact, got 'slow'");
  EXPECT_EQ(params(R"({"tint": [0, 0, 2]})"), "steps[1]: test_params: tint components must be in 0..1");
}

TEST_F(Pipelines, OutputErrors) {
  auto output = [&](const std::string& o) {
    return message_of(R"({"schema": "aamopt-pipeline/1", "steps": [{"filter": "test_fail"}], "output": )" +
                      o + "}");
  };
  EXPECT_EQ(output("3"), "output: expected an object, got number");
  EXPECT_EQ(output(R"({"encoding": "gzip"})"),
            "output: encoding must be \"text\" or \"binary\", got \"gzip\"");
  EXPECT_EQ(output(R"({"line_end": "cr"})"), "output: line_end must be \"crlf\" or \"lf\", got \"cr\"");
  EXPECT_EQ(output(R"({"encoding": "binary", "line_end": "lf"})"),
            "output: line_end applies to text output only (binary AAM uses LF)");
  EXPECT_EQ(output(R"({"precision": 21})"),
            "output: precision must be an integer in 0..20 or null (shortest exact), got 21");
  EXPECT_EQ(output(R"({"precision": 2.5})"),
            "output: precision must be an integer in 0..20 or null (shortest exact), got 2.5");
  EXPECT_EQ(output(R"({"precison": 4})"),
            "output: unknown key 'precison' (expected encoding, line_end, precision)");
}

// ---- running ---------------------------------------------------------------------

/// One object "T" with a triangle (0,0,0) (1,0,0) (0,1,0).
Document triangle_document() {
  Document doc;
  Object o;
  o.name = "T";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  Group g;
  g.triangles.push_back(Triangle{{0, 1, 2}, 1});
  o.groups.push_back(g);
  doc.objects.push_back(o);
  return doc;
}

/// Records what the runner reports; cancels at report `cancel_at` (from 1),
/// or raises the interrupt flag there when `interrupt` is set.
class Recorder : public RunObserver {
public:
  void step_started(size_t index, size_t count, const Step& step) override {
    events.push_back("start " + std::to_string(index) + "/" + std::to_string(count) + " " + step.info().id);
  }
  bool step_progress(double) override {
    ++reports;
    if (reports == cancel_at) {
      if (interrupt) {
        request_interrupt();
        return true;
      }
      return false;
    }
    return true;
  }
  void step_finished(size_t index, size_t, const Step& step, const FilterResult& result) override {
    events.push_back("finish " + std::to_string(index) + " " + step.info().id + " " +
                     (result.status.ok() ? "ok" : "failed"));
  }
  std::vector<std::string> events;
  int reports = 0;
  int cancel_at = -1;
  bool interrupt = false;
};

std::vector<Step> steps_of(WithGoodPlugin&, const std::vector<std::optional<Step>>& s) {
  std::vector<Step> out;
  for (const auto& x : s) {
    EXPECT_TRUE(x.has_value());
    if (x) out.push_back(*x);
  }
  return out;
}

using Running = WithGoodPlugin;

TEST_F(Running, StepsRunInOrderAndReportTheirOutputs) {
  Document doc = triangle_document();
  std::vector<Step> steps = steps_of(*this, {step("test_translate:dx=1"), step("test_translate:dx=2.5")});
  Recorder rec;
  RunResult r = run_steps(doc, steps, &rec);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  // x moved by 1 + 2.5.
  EXPECT_EQ(doc.objects[0].positions[0].x, 3.5f);
  EXPECT_EQ(doc.objects[0].positions[1].x, 4.5f);
  EXPECT_EQ(doc.objects[0].positions[2].y, 1.0f);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[1].filter, "test_translate");
  EXPECT_EQ(r.steps[1].plugin, "testgood");
  EXPECT_EQ(r.steps[1].params.get_float("dx"), 2.5);
  ASSERT_EQ(r.steps[1].result.outputs.size(), 2u);
  EXPECT_EQ(r.steps[1].result.outputs[0].name, "vertices_moved");
  EXPECT_EQ(std::get<int64_t>(r.steps[1].result.outputs[0].value), 3);
  EXPECT_EQ(rec.events, (std::vector<std::string>{"start 0/2 test_translate", "finish 0 test_translate ok",
                                                  "start 1/2 test_translate", "finish 1 test_translate ok"}));
}

TEST_F(Running, AFailingStepStopsTheRun) {
  struct Case {
    const char* filter;
    Status::Code code;
    std::string message;
  };
  for (const Case& c : {Case{"test_fail", Status::Code::Unsupported, "test_fail: refuses every document"},
                        Case{"test_throw", Status::Code::InvalidInput,
                             "test_throw: internal error (the filter threw): boom"}}) {
    Document doc = triangle_document();
    std::vector<Step> steps =
        steps_of(*this, {step("test_translate"), step(c.filter), step("test_translate")});
    RunResult r = run_steps(doc, steps);
    EXPECT_EQ(r.status.code, c.code) << c.filter;
    EXPECT_EQ(r.status.message, c.message);
    ASSERT_EQ(r.steps.size(), 2u) << c.filter << ": the third step must not run";
    EXPECT_EQ(doc.objects[0].positions[1].x, 2.0f) << "only the first translate ran";
  }
  // A filter that leaves the document invalid fails with check_document's reason.
  Document doc = triangle_document();
  RunResult r = run_steps(doc, steps_of(*this, {step("test_break")}));
  EXPECT_EQ(r.status.code, Status::Code::InvalidInput);
  EXPECT_EQ(r.status.message.rfind("test_break: internal error: the filter left the document invalid (", 0),
            0u)
      << r.status.message;
  EXPECT_FALSE(check_document(doc).empty()); // indeed invalid: the caller must not write it
}

TEST_F(Running, TheObserverCancelsAtAProgressReport) {
  Document doc = triangle_document();
  Recorder rec;
  rec.cancel_at = 10;
  RunResult r = run_steps(doc, steps_of(*this, {step("test_progress"), step("test_translate")}), &rec);
  EXPECT_EQ(r.status.code, Status::Code::Cancelled);
  ASSERT_EQ(r.steps.size(), 1u);
  // test_progress stops at the first report answered with false.
  EXPECT_EQ(std::get<int64_t>(r.steps[0].result.outputs[0].value), 10);
  EXPECT_EQ(doc.objects[0].positions[1].x, 1.0f) << "test_translate must not have run";
}

TEST_F(Running, TheInterruptFlagCancels) {
  // Raised during a step (as the SIGINT handler would): that report already answers false.
  Document doc = triangle_document();
  Recorder rec;
  rec.cancel_at = 5;
  rec.interrupt = true;
  RunResult r = run_steps(doc, steps_of(*this, {step("test_progress")}), &rec);
  EXPECT_EQ(r.status.code, Status::Code::Cancelled);
  EXPECT_EQ(std::get<int64_t>(r.steps[0].result.outputs[0].value), 5);
  EXPECT_TRUE(interrupt_requested());
  // Still raised: the next run starts nothing.
  r = run_steps(doc, steps_of(*this, {step("test_translate")}));
  EXPECT_EQ(r.status.code, Status::Code::Cancelled);
  EXPECT_TRUE(r.steps.empty());
  EXPECT_EQ(doc.objects[0].positions[1].x, 1.0f);
  // A step that ignores progress still counts as cancelled when the flag
  // rose during it: its result must not be written.
  clear_interrupt();
  struct Raise : RunObserver {
    void step_started(size_t, size_t, const Step&) override { request_interrupt(); }
  } raise_at_start;
  r = run_steps(doc, steps_of(*this, {step("test_fail")}), &raise_at_start);
  EXPECT_EQ(r.status.code, Status::Code::Unsupported); // its own failure wins
  r = run_steps(doc, steps_of(*this, {step("test_params")}), &raise_at_start);
  EXPECT_EQ(r.status.code, Status::Code::Cancelled);
  clear_interrupt();
}

TEST_F(Running, SigintCancelsTheRunningStep) {
  install_interrupt_handler();
  Document doc = triangle_document();
  // test_interrupt raises SIGINT itself: without the handler this process
  // would die here.
  RunResult r = run_steps(doc, steps_of(*this, {step("test_interrupt"), step("test_translate")}));
  EXPECT_EQ(r.status.code, Status::Code::Cancelled);
  EXPECT_EQ(r.status.message, "test_interrupt: cancelled");
  EXPECT_EQ(r.steps.size(), 1u);
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
}

// ---- progress bar ------------------------------------------------------------------

std::string bar_output(bool enabled, const std::vector<double>& fractions) {
  std::FILE* f = std::tmpfile();
  {
    Step s;
    Loaded l; // a step needs a filter: take one from the good plugin
    TempDir dir;
    copy(kGood, dir, "aamopt_filter_testgood.so");
    l = load({dir.str()});
    s = default_step(*l.registry.find("test_progress"));
    ProgressBar bar(f, enabled);
    bar.step_started(1, 3, s);
    for (double x : fractions)
      bar.step_progress(x);
    bar.step_finished(1, 3, s, FilterResult{});
  }
  std::fflush(f);
  std::rewind(f);
  std::string out;
  for (int c; (c = std::fgetc(f)) != EOF;)
    out += static_cast<char>(c);
  std::fclose(f);
  return out;
}

size_t count(const std::string& s, const std::string& part) {
  size_t n = 0;
  for (size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1))
    ++n;
  return n;
}

TEST(ProgressBar, DrawsOnlyWhenThePercentageChanges) {
  // 0 % at the start, then 1000 reports between 0.500 and 0.5099: one
  // redraw (50 %), then 100 %; and a final erase.
  std::vector<double> fractions;
  for (int i = 0; i < 1000; ++i)
    fractions.push_back(0.5 + i * 0.00001);
  fractions.push_back(1.0);
  std::string out = bar_output(true, fractions);
  EXPECT_EQ(count(out, "\r\033[K"), 4u) << out; // 0 %, 50 %, 100 %, erase
  EXPECT_TRUE(contains(out, "[2/3] test_progress")) << out;
  EXPECT_TRUE(contains(out, "[###############...............]  50%")) << out;
  EXPECT_TRUE(contains(out, "100%")) << out;
  EXPECT_EQ(out.substr(out.size() - 4), "\r\033[K") << "the bar must be erased at the end";
  EXPECT_EQ(out.find('\n'), std::string::npos) << "a bar never adds lines";
  // Out-of-range reports are clamped on screen.
  out = bar_output(true, {-3.0, 7.0, std::nan("")});
  EXPECT_FALSE(contains(out, "-")) << out;
  EXPECT_TRUE(contains(out, "100%")) << out;
}

TEST(ProgressBar, DisabledDrawsNothing) {
  EXPECT_EQ(bar_output(false, {0.1, 0.5, 1.0}), "");
}

// ---- JSON ------------------------------------------------------------------------------

TEST_F(WithGoodPlugin, FilterJsonDescribesEveryParameter) {
  nlohmann::ordered_json j = filter_json(*registry_.find("test_params"));
  EXPECT_EQ(j["id"], "test_params");
  EXPECT_EQ(j["category"], "measure");
  EXPECT_EQ(j["plugin"], "testgood");
  EXPECT_EQ(j["library"], dir_ / "aamopt_filter_testgood.so");
  ASSERT_EQ(j["params"].size(), 8u);
  const auto& p = j["params"];
  EXPECT_EQ(p[0]["name"], "flag");
  EXPECT_EQ(p[0]["type"], "bool");
  EXPECT_EQ(p[0]["default"], false);
  EXPECT_EQ(p[0]["min"], nullptr);
  EXPECT_EQ(p[1]["type"], "int");
  EXPECT_EQ(p[1]["default"], 3);
  EXPECT_TRUE(p[1]["min"].is_number_integer());
  EXPECT_EQ(p[1]["min"], 1);
  EXPECT_EQ(p[1]["max"], 10);
  EXPECT_EQ(p[2]["type"], "float");
  EXPECT_EQ(p[2]["max"], 1.0);
  EXPECT_EQ(p[3]["type"], "percentage");
  EXPECT_EQ(p[4]["type"], "enum");
  EXPECT_EQ(p[4]["choices"], nlohmann::ordered_json::array({"fast", "exact"}));
  EXPECT_EQ(p[3]["choices"], nullptr);
  EXPECT_EQ(p[6]["type"], "color");
  EXPECT_EQ(p[6]["default"], nlohmann::ordered_json::array({1.0, 1.0, 1.0}));
  EXPECT_EQ(p[7]["type"], "path");
  // The translate filter's dx is bounded; unbounded ends are null.
  nlohmann::ordered_json t = filter_json(*registry_.find("test_params"));
  EXPECT_EQ(t["params"][5]["min"], nullptr); // a string has no range
}

TEST_F(WithGoodPlugin, StepRunJsonUsesNaturalTypes) {
  Document doc = triangle_document();
  RunResult r =
      run_steps(doc, steps_of(*this, {step("test_params:count=4,tint=0.1,0.5,1"), step("test_fail")}));
  ASSERT_EQ(r.steps.size(), 2u);
  nlohmann::ordered_json j = step_run_json(r.steps[0]);
  EXPECT_EQ(j["filter"], "test_params");
  EXPECT_EQ(j["plugin"], "testgood");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["message"], nullptr);
  EXPECT_EQ(j["params"]["count"], 4);
  EXPECT_EQ(j["params"]["flag"], false);
  // 0.1f is printed as 0.1, not as the double nearest the float.
  EXPECT_EQ(j["params"]["tint"].dump(), "[0.1,0.5,1.0]");
  EXPECT_EQ(j["outputs"]["count"], "4"); // test_params echoes values as text
  EXPECT_EQ(j["summary"], "echoed 8 parameters");
  // Keys in the documented order.
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it)
    keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"filter", "plugin", "params", "status", "message", "summary",
                                            "outputs"}));
  nlohmann::ordered_json f = step_run_json(r.steps[1]);
  EXPECT_EQ(f["status"], "failed");
  EXPECT_EQ(f["message"], "test_fail: refuses every document");
}

} // namespace
