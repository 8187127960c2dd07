// `aamopt filters [--json]`: every loaded filter with its category,
// description and parameters (MeshLab-style listing).
#include "command.h"
#include "exit_codes.h"
#include "filter_text.h"
#include "plugins.h"

#include <aam/host/json_values.h>
#include <aam/host/filter_json.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>

namespace aam::cli {

namespace {

struct FiltersOptions {
  bool json = false;
  bool markdown = false;
};

int run_filters(const FiltersOptions& options) {
  const LoadedFilters& loaded = loaded_filters();
  const host::FilterRegistry& registry = loaded.registry;
  if (options.markdown) {
    fmt::print("{}", filters_markdown(registry));
    return kExitOk;
  }
  if (options.json) {
    nlohmann::ordered_json j;
    j["schema"] = "aamopt-filters/1";
    nlohmann::ordered_json filters = nlohmann::ordered_json::array();
    for (const host::RegisteredFilter& f : registry.filters())
      filters.push_back(host::filter_json(f));
    j["filters"] = std::move(filters);
    nlohmann::ordered_json plugins = nlohmann::ordered_json::array();
    for (const host::PluginRecord& p : registry.plugins())
      plugins.push_back({{"name", p.name}, {"path", p.path}, {"filter_count", p.filter_count}});
    j["plugins"] = std::move(plugins);
    nlohmann::ordered_json dirs = nlohmann::ordered_json::array();
    for (const host::PluginDirectory& d : loaded.directories)
      dirs.push_back(d.path);
    j["directories"] = std::move(dirs);
    nlohmann::ordered_json problems = nlohmann::ordered_json::array();
    for (const host::LoadMessage& m : loaded.messages)
      problems.push_back({{"path", m.path}, {"message", m.message}});
    j["load_messages"] = std::move(problems);
    fmt::print("{}\n", host::json_text(j));
    return kExitOk;
  }
  size_t plugins = registry.plugins().size();
  fmt::print("{} filter{} from {} plugin{} (searched: {})\n", registry.filters().size(),
             registry.filters().size() == 1 ? "" : "s", plugins, plugins == 1 ? "" : "s",
             searched_directories(loaded));
  for (const host::RegisteredFilter& f : registry.filters())
    fmt::print("\n{}", describe_filter(f, false));
  return kExitOk;
}

} // namespace

Command register_filters(CLI::App& parent) {
  auto options = std::make_shared<FiltersOptions>();
  CLI::App* app = parent.add_subcommand("filters", "List the loaded filters with their parameters.");
  CLI::Option* json = app->add_flag("--json", options->json,
                                    "Print the list as JSON (schema aamopt-filters/1, see docs/cli.md)");
  app->add_flag("--markdown", options->markdown,
                "Print the filters as Markdown, parameters and outputs in tables (docs/filters.md is this)")
      ->excludes(json);
  app->footer("Plugins (aamopt_filter_*.so) are loaded from the directory of the aamopt binary, then\n"
              "../lib/aamopt beside it (installed layout), then each directory of $AAMOPT_PLUGIN_PATH\n"
              "(colon-separated); files in name order within a directory. Of two filters with the same id\n"
              "the first loaded wins. A plugin that cannot be used gives one warning line on stderr,\n"
              "naming the file and the reason, and the others are listed as usual (exit 0).\n\n"
              "Examples:\n"
              "  aamopt filters\n"
              "  AAMOPT_PLUGIN_PATH=~/aam-plugins aamopt filters --json | jq '.filters[].id'");
  return {app, [options] { return run_filters(*options); }};
}

} // namespace aam::cli
