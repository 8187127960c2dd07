// `aamopt optimize IN -o OUT [step flags] [--filter ID:key=value,...]`: the
// core filters in their fixed sensible order, then any --filter steps.
#include "command.h"
#include "exit_codes.h"
#include "plugins.h"
#include "session.h"

#include "host/pipeline.h"

#include <fmt/format.h>

#include <memory>

namespace aam::cli {

namespace {

/// The weld filter's parameter that --weld=TOL sets (a percentage of the
/// bounding-box diagonal; see `aamopt help weld`).
constexpr const char* kWeldTolerance = "tolerance";
/// What CLI11 stores for `--weld` without a value: use the weld filter's
/// own default tolerance.
constexpr const char* kWeldDefault = "true";

struct OptimizeOptions {
  std::string in;
  OutputFlags output;
  bool weld_given = false;
  std::string weld; ///< kWeldDefault: --weld alone; else TOL
  bool normals = false, split = false, compact = false, cleanup = false, reorder = false;
  std::vector<std::string> filters;
};

int run_optimize(const OptimizeOptions& o) {
  const char* cmd = "optimize";
  const LoadedFilters& loaded = loaded_filters();
  auto step_of = [&](const std::string& text, const std::string& flag, std::vector<host::Step>& steps) {
    std::string error;
    std::optional<host::Step> step = host::parse_step(text, loaded.registry, &error);
    if (!step) {
      usage_error(cmd, fmt::format("{}: {}{}", flag, error,
                                   loaded.registry.find(text.substr(0, text.find(':')))
                                       ? ""
                                       : fmt::format(" (searched: {})", searched_directories(loaded))));
      return false;
    }
    steps.push_back(std::move(*step));
    return true;
  };

  // The fixed order: cleanup first (fewer materials and groups for the rest
  // to walk), weld before normals (normals average across welded
  // vertices), normals before split (split keys vertices by normal), reorder
  // last (every earlier step changes the index order it optimizes).
  const bool any =
      !o.weld.empty() || o.normals || o.split || o.compact || o.cleanup || o.reorder || !o.filters.empty();
  std::vector<host::Step> steps;
  if (!any) {
    for (const char* id : {"cleanup", "weld", "reorder"})
      if (!step_of(id, "the default recipe", steps)) return kExitUsage;
  } else {
    if (o.cleanup && !step_of("cleanup", "--cleanup", steps)) return kExitUsage;
    if (o.weld_given) {
      if (!step_of("weld", "--weld", steps)) return kExitUsage;
      if (o.weld != kWeldDefault) {
        host::Step& weld = steps.back();
        if (std::string problem = weld.params.set_text(weld.info(), kWeldTolerance, o.weld); !problem.empty())
          return usage_error(cmd, "--weld=" + o.weld + ": " + problem);
      }
    }
    if (o.normals && !step_of("normals", "--normals", steps)) return kExitUsage;
    if (o.split && !step_of("split", "--split", steps)) return kExitUsage;
    if (o.compact && !step_of("compact", "--compact", steps)) return kExitUsage;
    if (o.reorder && !step_of("reorder", "--reorder", steps)) return kExitUsage;
  }
  for (const std::string& f : o.filters)
    if (!step_of(f, "--filter " + f, steps)) return kExitUsage;

  SessionRequest request;
  request.command = cmd;
  request.in = o.in;
  request.flags = o.output;
  request.steps = std::move(steps);
  return run_session(request);
}

} // namespace

Command register_optimize(CLI::App& parent) {
  auto options = std::make_shared<OptimizeOptions>();
  CLI::App* app = parent.add_subcommand(
      "optimize", "Clean, weld, compute normals, split or compact, and reorder an AAM file for rendering.");
  app->add_option("IN", options->in, "Input AAM file (text or binary, any extension)")->required();
  OutputOptions out = add_output_options(app, options->output);
  CLI::Option* weld =
      app->add_flag("--weld", options->weld,
                    "Merge equal vertices; --weld=TOL merges those within TOL % of the bounding-box diagonal")
          ->option_text("[=TOL]");
  app->add_flag("--normals", options->normals, "Per-corner normals from the smoothing groups");
  CLI::Option* split = app->add_flag("--split", options->split, "Unified render vertices (pre-split layout)");
  CLI::Option* compact =
      app->add_flag("--compact", options->compact, "Separate, minimal position and texture-vertex lists");
  split->excludes(compact);
  compact->excludes(split);
  app->add_flag("--cleanup", options->cleanup,
                "Drop empty groups and objects, unused and duplicate materials");
  app->add_flag("--reorder", options->reorder, "Reorder triangles and vertices for the GPU's vertex cache");
  app->add_option("--filter", options->filters,
                  "Run filter ID (any loaded filter: aamopt filters) with parameters key=value, after the "
                  "steps above; repeatable, run in command-line order")
      ->allow_extra_args(false)
      ->type_name("ID[:key=value,...]");
  app->footer(
      std::string("Steps run in this order, whatever the order of the flags: --cleanup, --weld,\n"
                  "--normals, --split or --compact, --reorder, then each --filter in command-line order.\n"
                  "Without any step flag (--filter counts as one) the default recipe runs:\n"
                  "cleanup, weld, reorder. A value with commas (a color r,g,b) continues after a comma\n"
                  "without '='. An unknown filter or parameter, or a bad value, is a usage error.\n\n") +
      session_help() +
      "\nExamples:\n"
      "  aamopt optimize scene.aam -o scene-opt.aam\n"
      "  aamopt optimize scene.aam -o scene-opt.aam --binary --weld=0.01 --normals --split --reorder\n"
      "  aamopt optimize scene.aam --in-place --filter weld:tolerance=0.5 --json report.json");
  return {app, [options, out, weld] {
            OptimizeOptions o = *options;
            finish_output_flags(out, o.output);
            o.weld_given = weld->count() > 0;
            return run_optimize(o);
          }};
}

} // namespace aam::cli
