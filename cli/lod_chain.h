// LOD chains for `aamopt optimize --simplify R0,R1,...`: the ratios, the
// file of each level, and the simplify step of each level. The session
// (session.h) runs the levels and writes them.
#pragma once

#include "host/pipeline.h"

#include <optional>
#include <string>
#include <vector>

namespace aam::cli {

/// The filter id the chain runs for each level.
inline constexpr const char* kSimplifyFilter = "simplify";

/// A LOD chain: the steps before it (cleanup, weld) run once on IN; then
/// for each level, `simplify` with that level's target on the previous
/// level's document (level 0: the document after the steps before), and
/// `finish` (normals, split or compact, reorder, --filter steps) on a copy
/// of it, which is written.
struct LodRequest {
  /// Fractions of the triangles entering the chain, strictly decreasing,
  /// each in (0, 1] (parse_lod_ratios checks).
  std::vector<double> ratios;
  /// The simplify step with the user's other parameters (--simplify-params);
  /// its target is set per level by lod_step.
  host::Step simplify;
  std::vector<host::Step> finish;
};

/// The request of `--simplify RATIOS [--simplify-params PARAMS]` with the
/// steps after simplify: the ratios parsed (parse_lod_ratios), the simplify
/// filter found in `registry` with PARAMS (`key=value,...`, as --filter
/// takes them; `ratio` and `target_triangles` are refused: each level sets
/// them). On error returns nothing and sets `*error` to one line naming the
/// option.
std::optional<LodRequest> make_lod_request(const std::string& ratios, const std::string& params,
                                           const host::FilterRegistry& registry,
                                           std::vector<host::Step> finish, std::string* error);

/// Parses `0.5,0.25,0.1` (also `50%,25%,10%`). Each ratio must be in (0, 1]
/// and smaller than the one before (each level is made from the previous).
/// On error returns nothing and sets `*error` to one line.
std::optional<std::vector<double>> parse_lod_ratios(const std::string& text, std::string* error);

/// The file of level `level` of a chain written to `out`: `_lod<level>`
/// inserted before the extension (`scene.aam` -> `scene_lod0.aam`,
/// `a/b.v2/scene.AAM` -> `a/b.v2/scene_lod0.AAM`); an `out` without an
/// extension gets `_lod<level>.aam` appended (`scene` -> `scene_lod0.aam`).
std::string lod_file(const std::string& out, size_t level);

/// The triangle target of a level: round(ratio * base), at least 1.
size_t lod_target(double ratio, size_t base_triangles);

/// `simplify` set up to take a document of `current_triangles` triangles
/// down to `target` triangles: its `target_triangles` parameter where it has
/// one, and `ratio` = target / current (at most 1; where the filter has
/// both, the ratio is set just above that so that the absolute target is
/// the one that stops it). Returns "" or a message naming the parameter.
std::string lod_step(const host::Step& simplify, size_t target, size_t current_triangles, host::Step* out);

} // namespace aam::cli
