// `aamopt optimize IN -o OUT [step flags] [--filter ID:key=value,...]`: the
// core filters in their fixed sensible order, then any --filter steps.
#include "command.h"
#include "exit_codes.h"
#include "plugins.h"
#include "session.h"

#include <aam/core_filter_names.h>
#include <aam/host/pipeline.h>
#include <aam/host/plan.h>

#include <fmt/format.h>

#include <memory>

namespace aam::cli {

namespace {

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
  bool strict_targets = false;
  size_t samples = measure::kQuickSamples;
  double hausdorff_error = measure::kQuickHausdorffError;
};

/// The LOD chain of `--simplify RATIOS [--simplify-params PARAMS]`: the
/// simplify filter with PARAMS (`key=value,...`, as --filter takes them;
/// ratio and target_triangles are set per level) and `finish` after it.
/// Returns "" or the problem, naming the option.
std::string lod_chain(const std::string& ratios, const std::string& params,
                      const host::FilterRegistry& registry, std::vector<host::Step> finish,
                      host::LodChain* chain) {
  std::string problem;
  std::optional<std::vector<double>> parsed = host::parse_lod_ratios(ratios, &problem);
  if (!parsed) return "--simplify " + ratios + ": " + problem;
  const std::string flag = params.empty() ? "--simplify" : "--simplify-params " + params;
  const std::string id(core_filters::kSimplify);
  std::vector<std::string> given;
  std::optional<host::Step> step =
      host::parse_step(params.empty() ? id : id + ":" + params, registry, &problem, &given);
  if (!step) return flag + ": " + problem;
  if (problem = host::check_reducer(*step, given); !problem.empty()) return flag + ": " + problem;
  *chain = host::LodChain{std::move(*parsed), std::move(*step), std::move(finish)};
  return {};
}

int run_optimize(const OptimizeOptions& o) {
  const char* cmd = "optimize";
  const LoadedFilters& loaded = loaded_filters();
  auto searched = [&](std::string_view id) {
    return loaded.registry.find(id) ? std::string()
                                    : fmt::format(" (searched: {})", searched_directories(loaded));
  };
  auto step_of = [&](std::string_view text, const std::string& flag, std::vector<host::Step>& steps) {
    std::string error;
    std::optional<host::Step> step = host::parse_step(text, loaded.registry, &error);
    if (!step) {
      usage_error(cmd, fmt::format("{}: {}{}", flag, error, searched(text.substr(0, text.find(':')))));
      return false;
    }
    steps.push_back(std::move(*step));
    return true;
  };
  namespace core = core_filters;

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
    if (!step_of(core::kCleanup, "the default recipe", before) ||
        !step_of(core::kWeld, "the default recipe", before) ||
        !step_of(core::kReorder, "the default recipe", after))
      return kExitUsage;
  } else {
    if (o.cleanup && !step_of(core::kCleanup, "--cleanup", before)) return kExitUsage;
    if (o.weld_given) {
      if (!step_of(core::kWeld, "--weld", before)) return kExitUsage;
      if (o.weld != kWeldDefault) {
        host::Step& weld = before.back();
        if (std::string problem = weld.params.set_text(weld.info(), core::weld::kTolerance, o.weld);
            !problem.empty())
          return usage_error(cmd, "--weld=" + o.weld + ": " + problem);
      }
    }
    if (o.normals && !step_of(core::kNormals, "--normals", after)) return kExitUsage;
    if (o.split && !step_of(core::kSplit, "--split", after)) return kExitUsage;
    if (o.compact && !step_of(core::kCompact, "--compact", after)) return kExitUsage;
    if (o.reorder && !step_of(core::kReorder, "--reorder", after)) return kExitUsage;
  }
  for (const std::string& f : o.filters)
    if (!step_of(f, "--filter " + f, after)) return kExitUsage;

  SessionRequest request;
  if (!o.simplify.empty()) {
    host::LodChain chain;
    if (std::string problem =
            lod_chain(o.simplify, o.simplify_params, loaded.registry, std::move(after), &chain);
        !problem.empty())
      return usage_error(cmd, problem + searched(core::kSimplify));
    request.plan.lod = std::move(chain);
    after.clear();
  } else if (!o.simplify_params.empty()) {
    return usage_error(cmd, "--simplify-params needs --simplify");
  }
  before.insert(before.end(), std::make_move_iterator(after.begin()), std::make_move_iterator(after.end()));

  request.command = cmd;
  request.strict_targets = o.strict_targets;
  request.in = o.in;
  request.flags = o.output;
  request.plan.steps = std::move(before);
  if (o.compare) {
    measure::DistanceOptions distance;
    distance.samples = o.samples;
    distance.hausdorff_error = o.hausdorff_error;
    request.compare = distance;
  }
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
  app->add_flag("--strict-targets", options->strict_targets,
                "A level ending more than 10 % above its triangle target fails the run (exit 1, nothing "
                "written) instead of a warning");
  CLI::Option* compare =
      app->add_flag("--compare", options->compare,
                    "Measure each written file against IN (Hausdorff, mean, RMS; see aamopt compare)");
  app->add_option("--samples", options->samples,
                  "With --compare: quadrature points per surface for the mean and RMS")
      ->check(CLI::Range(size_t(1), size_t(100000000)))
      ->default_val(measure::kQuickSamples)
      ->needs(compare);
  app->add_option("--hausdorff-error", options->hausdorff_error,
                  "With --compare: largest error of the Hausdorff distances, as a fraction of IN's diagonal")
      ->check(finite_number())
      ->check(CLI::Range(1e-9, 1.0))
      ->default_val(measure::kQuickHausdorffError)
      ->needs(compare);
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
                  "simplify's error; --compare adds the distances to IN, measured as aamopt compare\n"
                  "does but bounded for speed (--hausdorff-error 0.001 of IN's diagonal and --samples\n"
                  "20000 by default; a progress line shows which level is measured).\n\n") +
      session_help() + report_help() +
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
