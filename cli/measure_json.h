// Surface distances and UV stretch as JSON: the pieces of `aamopt compare
// --json` (documented key by key in docs/cli.md) that the `optimize` report
// reuses for its measured levels.
#pragma once

#include "surface_distance.h"
#include "uv_stretch.h"

#include <nlohmann/json.hpp>

#include <array>

namespace aam::cli {

/// Version of the `compare --json` shape, the value of its "schema" key.
/// Adding keys keeps the version; renaming, removing or retyping one bumps it.
inline constexpr const char* kCompareSchema = "aamopt-compare/1";

/// {"hausdorff", "mean", "rms"} (numbers; null when not finite).
nlohmann::ordered_json distances_json(const measure::Distances& d);

/// {"symmetric": distances, "a_to_b": distances + sampling, "b_to_a": ...}
/// in absolute units, where sampling is "sample_count", "mean_error_bound",
/// "rms_error_bound", "sampled_max".
nlohmann::ordered_json distance_json(const measure::SurfaceDistance& d);

/// {"symmetric", "a_to_b", "b_to_a"}: distances divided by A's diagonal.
nlohmann::ordered_json fraction_json(const measure::SurfaceDistance& d);

/// [{"layer": 0, "a": stretch or null, "b": stretch or null, "change"},
///  {"layer": 1, ...}]: a layer's stretch is null where the document has no
/// triangle on it; "change" is {"l2_normalized", "l2_group_normalized"}, B
/// minus A, or null unless both measured the layer.
nlohmann::ordered_json uv_stretch_json(const std::array<measure::UvStretch, 2>& a,
                                       const std::array<measure::UvStretch, 2>& b);

} // namespace aam::cli
