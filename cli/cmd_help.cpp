// `aamopt help FILTER [--json]`: one filter in detail, with how to call it
// from the command line and from a pipeline.
#include "command.h"
#include "exit_codes.h"
#include "filter_text.h"
#include "plugins.h"
#include "session.h"

#include <aam/host/json_values.h>
#include <aam/host/filter_json.h>
#include <aam/host/pipeline.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>

namespace aam::cli {

namespace {

struct HelpOptions {
  std::string filter;
  bool json = false;
};

int run_help(const HelpOptions& options) {
  const LoadedFilters& loaded = loaded_filters();
  const host::RegisteredFilter* f = loaded.registry.find(options.filter);
  if (!f)
    return usage_error("help", fmt::format("no filter '{}' (loaded: {}; searched: {})", options.filter,
                                           loaded.registry.id_list(), searched_directories(loaded)));
  if (options.json) {
    fmt::print("{}\n", host::json_text(host::filter_json(*f)));
    return kExitOk;
  }
  fmt::print("{}", describe_filter(*f, true));
  // How to call it, with every parameter at its default.
  const FilterInfo& info = f->info();
  std::string assignments;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const ParamSpec& p : info.params) {
    assignments += (assignments.empty() ? ":" : ",") + p.name + "=" + param_value_text(p.default_value);
    params[p.name] = host::param_value_json(p.default_value);
  }
  nlohmann::ordered_json step = {{"filter", info.id}, {"params", params}};
  fmt::print("\n  use (every parameter at its default):\n"
             "    aamopt optimize IN -o OUT --filter {}{}\n"
             "    pipeline step: {}\n",
             info.id, assignments, host::json_text(step, -1));
  return kExitOk;
}

} // namespace

Command register_help(CLI::App& parent) {
  auto options = std::make_shared<HelpOptions>();
  CLI::App* app = parent.add_subcommand("help", "Describe one filter: parameters, defaults, ranges, usage.");
  app->add_option("FILTER", options->filter, "Filter id, as `aamopt filters` lists it")->required();
  app->add_flag("--json", options->json, "Print the filter as JSON (one element of `filters --json`)");
  app->footer("An unknown FILTER is a usage error (exit 2) naming the loaded filters.\n\n"
              "Examples:\n"
              "  aamopt help weld\n"
              "  aamopt help normals --json");
  return {app, [options] { return run_help(*options); }};
}

} // namespace aam::cli
