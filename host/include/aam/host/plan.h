// Plans: what runs on a document and which documents come out of it.
//
// A plan is data: steps, run once in order, and optionally an LOD chain.
// Each level of a chain is reduced from the previous level's document (level
// 0 from the document after the steps) by its reducing step set to the
// level's triangle target, then finished by the finishing steps on a copy of
// its own (normals, split, reorder are recomputed per level). `optimize
// --simplify 0.5,0.25,0.1` and a pipeline file's "lod" object describe the
// same plan, so the command line, pipelines and the build stage run LOD
// chains the same way.
//
// A plan is a pure function of the document and its steps (no clock, no
// environment): equal inputs give equal outputs and reports.
#pragma once

#include <aam/host/pipeline.h>
#include <aam/host/run.h>

#include <aam/aamio.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aam::host {

/// One document a plan gives: the whole result, or one level of a chain.
struct PlanOutput {
  Document doc;
  /// Chains only: the level's own steps (the reducing step, then the
  /// finishing steps), its number, ratio and triangle target.
  std::vector<StepRun> steps;
  size_t level = 0;
  double ratio = 0;
  size_t target = 0;
  /// The level ended more than 10 % above its target (missed_target).
  bool missed = false;
  /// Then, what the reducing step said held it (its kLimitOutput), or "".
  std::string limit;
  /// The files the steps made for this output (FilterResult::files), to be
  /// written beside it; a later file of the same name replaces an earlier.
  /// With a chain, the files the steps before the chain made are in every
  /// level's list.
  std::vector<FilterFile> files;
};

/// True when `triangles` is more than 10 % above `target`: a level that
/// missed its target enough for the user to hear about it.
bool missed_target(size_t triangles, size_t target);

struct PlanResult {
  /// Ok; Cancelled; or the failing step's status ("weld: ...").
  Status status;
  /// The steps before the chain (every step without one), in order; when
  /// the run stopped in them, the last one is the step that failed.
  std::vector<StepRun> steps;
  /// One output without a chain; one per level with one, in level order.
  /// Complete only when status is ok: a failed or cancelled plan must not
  /// be written.
  std::vector<PlanOutput> outputs;
  /// Triangles of the document entering the chain (after the steps).
  size_t chain_triangles = 0;
};

/// Runs `plan` on `doc` (taken by value: it becomes the output, or level
/// 0's input). The observer sees every step, and level_started before each
/// level of a chain. Steps that declare kOutputNameParam and leave it empty
/// get plan.output_name (a level of a chain of several: with "_lod<level>"
/// appended), and those that declare kInputDirectoryParam plan.input_dir.
PlanResult run_plan(Document doc, const Plan& plan, RunObserver* observer = nullptr);

/// The "error" output of the reducing step among a level's steps (the
/// filter whose id is `reducer`), as a number, if it reported one.
std::optional<double> reported_error(const std::vector<StepRun>& steps, std::string_view reducer);

/// Parses `0.5,0.25,0.1` (also `50%,25%,10%`) and checks it as check_lod_ratios
/// does. On error returns nothing and sets `*error` to one line.
std::optional<std::vector<double>> parse_lod_ratios(std::string_view text, std::string* error);

/// "" when every ratio is in (0, 1] and smaller than the one before (each
/// level is made from the previous one), else one line saying which is not.
std::string check_lod_ratios(const std::vector<double>& ratios);

/// "" when `filter` can reduce a chain's levels (it has a target_triangles
/// or a ratio parameter, kTargetTrianglesParam / kRatioParam) and `step`
/// does not set either itself (each level sets them); else one line.
std::string check_reducer(const Step& step, const std::vector<std::string>& given);

/// The file of level `level` of a chain written to `out`: `_lod<level>`
/// inserted before the extension (`scene.aam` -> `scene_lod0.aam`,
/// `a/b.v2/scene.AAM` -> `a/b.v2/scene_lod0.AAM`); an `out` without an
/// extension gets `_lod<level>.aam` appended (`scene` -> `scene_lod0.aam`).
std::string lod_file(const std::string& out, size_t level);

/// The triangle target of a level: round(ratio * base), at least 1.
size_t lod_target(double ratio, size_t base_triangles);

/// `reduce` set up to take a document of `current_triangles` triangles down
/// to `target` triangles: its target_triangles parameter where it has one,
/// and its ratio = target / current (at most 1; where the filter has both,
/// the ratio is set just above that so that the absolute target is the one
/// that stops it). Returns "" or a message naming the parameter.
std::string lod_step(const Step& reduce, size_t target, size_t current_triangles, Step* out);

} // namespace aam::host
