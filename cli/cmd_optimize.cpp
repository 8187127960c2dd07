// `aamopt optimize IN -o OUT [step flags] [--filter ID:key=value,...]`: the
// core filters in their fixed sensible order, then any --filter steps.
#include "command.h"
#include "exit_codes.h"
#include "lod_chain.h"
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
  std::string simplify;        ///< --simplify R[,R...]: "" = none
  std::string simplify_params; ///< --simplify-params key=value,...
  bool compare = false;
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
  // to walk), weld before simplify (collapses see welded vertices) and
  // before normals (normals average across welded vertices), simplify
  // before normals (they are recomputed from the simplified surface),
  // normals before split (split keys vertices by normal), reorder last
  // (every earlier step changes the index order it optimizes).
  const bool any =
      !o.weld.empty() || o.normals || o.split || o.compact || o.cleanup || o.reorder || !o.filters.empty();
  std::vector<host::Step> before, after;
  if (!any) {
    // The default recipe; --simplify goes into it after weld.
    if (!step_of("cleanup", "the default recipe", before) || !step_of("weld", "the default recipe", before) ||
        !step_of("reorder", "the default recipe", after))
      return kExitUsage;
  } else {
    if (o.cleanup && !step_of("cleanup", "--cleanup", before)) return kExitUsage;
    if (o.weld_given) {
      if (!step_of("weld", "--weld", before)) return kExitUsage;
      if (o.weld != kWeldDefault) {
        host::Step& weld = before.back();
        if (std::string problem = weld.params.set_text(weld.info(), kWeldTolerance, o.weld); !problem.empty())
          return usage_error(cmd, "--weld=" + o.weld + ": " + problem);
      }
    }
    if (o.normals && !step_of("normals", "--normals", after)) return kExitUsage;
    if (o.split && !step_of("split", "--split", after)) return kExitUsage;
    if (o.compact && !step_of("compact", "--compact", after)) return kExitUsage;
    if (o.reorder && !step_of("reorder", "--reorder", after)) return kExitUsage;
  }
  for (const std::string& f : o.filters)
    if (!step_of(f, "--filter " + f, after)) return kExitUsage;

  std::optional<LodRequest> lod;
  if (!o.simplify.empty()) {
    std::string error;
    lod = make_lod_request(o.simplify, o.simplify_params, loaded.registry, std::move(after), &error);
    if (!lod)
      return usage_error(cmd, error + (loaded.registry.find(kSimplifyFilter)
                                           ? ""
                                           : fmt::format(" (searched: {})", searched_directories(loaded))));
    after.clear();
  } else if (!o.simplify_params.empty()) {
    return usage_error(cmd, "--simplify-params needs --simplify");
  }
  before.insert(before.end(), after.begin(), after.end());

  SessionRequest request;
  request.command = cmd;
  request.in = o.in;
  request.flags = o.output;
  request.steps = std::move(before);
  request.lod = std::move(lod);
  request.compare = o.compare;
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
  app->add_option("--simplify", options->simplify,
                  "Simplify to R of the triangles (0..1 or a percentage); several decreasing ratios "
                  "write an LOD chain OUT_lod0.aam, OUT_lod1.aam, ..., each level from the previous")
      ->type_name("R[,R...]");
  app->add_option("--simplify-params", options->simplify_params,
                  "Other parameters of the simplify filter (aamopt help simplify), e.g. lock_borders=true")
      ->type_name("key=value,...");
  app->add_flag("--compare", options->compare,
                "Measure each written file against IN (Hausdorff, mean, RMS; see aamopt compare)");
  app->add_option("--filter", options->filters,
                  "Run filter ID (any loaded filter: aamopt filters) with parameters key=value, after the "
                  "steps above; repeatable, run in command-line order")
      ->allow_extra_args(false)
      ->type_name("ID[:key=value,...]");
  app->footer(
      std::string("Steps run in this order, whatever the order of the flags: --cleanup, --weld,\n"
                  "--simplify, --normals, --split or --compact, --reorder, then each --filter in\n"
                  "command-line order. Without any step flag (--filter counts as one; --simplify and\n"
                  "--compare do not) the default recipe runs: cleanup, weld, reorder (with --simplify:\n"
                  "cleanup, weld, simplify, reorder). A value with commas (a color r,g,b) continues\n"
                  "after a comma without '='. An unknown filter or parameter, or a bad value, is a usage\n"
                  "error.\n\n"
                  "LOD chains: --simplify 0.5,0.25,0.1 writes OUT_lod0.aam, OUT_lod1.aam, OUT_lod2.aam\n"
                  "(`_lodN` before OUT's extension; an OUT without one gets `_lodN.aam`). The steps\n"
                  "before simplify run once; each level is simplified from the previous one to its\n"
                  "ratio of the triangles entering the chain, then gets the later steps (normals,\n"
                  "split, reorder, --filter) on its own copy. Nothing is written unless every level\n"
                  "succeeds. One ratio writes OUT itself. A line per level gives its triangles and\n"
                  "simplify's error; --compare adds the distances to IN.\n\n") +
      session_help() +
      "\nExamples:\n"
      "  aamopt optimize scene.aam -o scene-opt.aam\n"
      "  aamopt optimize scene.aam -o scene-opt.aam --binary --weld=0.01 --normals --split --reorder\n"
      "  aamopt optimize scene.aam -o scene.aam --simplify 0.5,0.25,0.1 --normals --reorder --compare\n"
      "  aamopt optimize scene.aam --in-place --filter weld:tolerance=0.5 --json report.json");
  return {app, [options, out, weld] {
            OptimizeOptions o = *options;
            finish_output_flags(out, o.output);
            o.weld_given = weld->count() > 0;
            return run_optimize(o);
          }};
}

} // namespace aam::cli
