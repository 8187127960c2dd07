// Steps and pipelines: a filter with its parameter values, written on a
// command line (`weld:tolerance=0.5,keep_degenerate=true`) or in a pipeline
// file (`{"schema": "aamopt-pipeline/1", "steps": [...]}`, documented in
// README.md, "Pipelines").
//
// Everything is checked before any step runs, with messages that name the
// step and the key, so a bad pipeline fails at once and never after half
// of a folder of assets.
#pragma once

#include <aam/host/filter_registry.h>

#include <aam/aamio.h>
#include <aam/filter.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aam::host {

/// One filter to run with every one of its parameters set (the defaults for
/// those not given).
struct Step {
  const Filter* filter = nullptr;
  std::string plugin; ///< the plugin that provided it, for reports
  ParamSet params;

  const FilterInfo& info() const { return filter->info(); }
};

/// A step with every parameter at its default.
Step default_step(const RegisteredFilter& filter);

/// Parses a step written as `ID` or `ID:key=value,key=value,...`. Each value
/// is parsed by ParamSet::set_text (its type's text form: `true`, `3`,
/// `0.5`, `0.5%`, a choice, `r,g,b` or `#rrggbb`, any text). A piece
/// without `=` continues the previous value, so `tint=1,0.5,0` is one color;
/// spaces around keys and values are dropped.
///
/// The parameters are then checked against each other (Filter::check).
///
/// On error returns nothing and sets `*error` to one line starting with the
/// filter id where there is one: "weld: tolerance takes a number, got 'x'",
/// "no filter 'wled' (loaded: cleanup, weld)". `given`, when not null, gets
/// the names of the parameters the text sets.
std::optional<Step> parse_step(std::string_view text, const FilterRegistry& registry, std::string* error,
                               std::vector<std::string>* given = nullptr);

/// The `output` object of a pipeline: how to write the result. Unset members
/// leave the choice to the command line (and then to the writer's defaults).
struct OutputSettings {
  std::optional<Encoding> encoding;
  std::optional<LineEnd> line_end;
  std::optional<int> precision; ///< 0..WriteOptions::kMaxPrecision
};

/// An LOD chain (see plan.h): the reducing step (a filter with a
/// target_triangles or ratio parameter, e.g. simplify, with the user's other
/// parameters), the ratios of the triangles entering the chain (strictly
/// decreasing, each in (0, 1]), and the steps that finish each level.
struct LodChain {
  std::vector<double> ratios;
  Step reduce;
  std::vector<Step> finish;
};

/// What runs on a document: the steps, then the chain if there is one.
struct Plan {
  std::vector<Step> steps;
  std::optional<LodChain> lod;
  /// The stem of the file the result is written to ("scene" for
  /// out/scene.aam; the levels of a chain of several are "scene_lod0", ...,
  /// as their files are named): run_plan gives
  /// it to every step that declares kOutputNameParam and leaves it empty, so
  /// the files a filter makes (lightmap pages) are named after their
  /// document. "" leaves those parameters as they are.
  std::string output_name;
  /// The directory of the input ("" for the current one is "."): given
  /// like output_name to every step that declares kInputDirectoryParam and
  /// leaves it empty. "" leaves those parameters as they are.
  std::string input_dir;
};

/// A pipeline file: a plan and how to write what it gives.
struct Pipeline : Plan {
  OutputSettings output;
};

/// The `schema` value of pipeline files this host reads.
inline constexpr const char* kPipelineSchema = "aamopt-pipeline/1";

/// Where a pipeline is wrong: a line and column for JSON syntax errors (0
/// otherwise) and one line naming the step and key, e.g.
/// "steps[1]: weld: tolerance must be in 0..100, got 150".
struct PipelineError {
  uint32_t line = 0;
  uint32_t column = 0;
  std::string message;
};

/// Parses and checks a pipeline file's text against the loaded filters:
/// the schema name, every key (unknown keys are errors, so a misspelt key is
/// never silently ignored), each filter id, each parameter's name and value
/// (its JSON type must be the parameter's natural one: bool, integer,
/// number, string, or [r, g, b]; range and choices through ParamSet::set),
/// each step's parameters against each other (Filter::check), the LOD chain
/// ("lod": ratios, reducing step, finishing steps) and the output settings.
/// Returns nothing and sets `*error` on the first problem.
std::optional<Pipeline> parse_pipeline(std::string_view json_text, const FilterRegistry& registry,
                                       PipelineError* error);

} // namespace aam::host
