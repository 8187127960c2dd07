// The core filters' ids, and the names of the parameters programs set on
// them, declared once: each filter's binding table (filters/<id>.cpp) and
// the command line (`optimize --weld=TOL`, `convert`'s normals) use these
// constants, so renaming one is a compile error, not a failure at run time.
//
// This header is the one part of the filters layer that its clients see
// (target aam_filter_names): names only, no code. The CLI never includes a
// filter's own header and never links a filter: it runs them through the
// host (aam/host/run.h), loaded from the core plugin.
#pragma once

#include <string_view>

namespace aam::core_filters {

inline constexpr std::string_view kCleanup = "cleanup";
inline constexpr std::string_view kWeld = "weld";
inline constexpr std::string_view kCompact = "compact";
inline constexpr std::string_view kNormals = "normals";
inline constexpr std::string_view kSplit = "split";
inline constexpr std::string_view kReorder = "reorder";
inline constexpr std::string_view kSimplify = "simplify";
inline constexpr std::string_view kBake = "bake";

namespace weld {
/// Percentage of the bounding-box diagonal (`optimize --weld=TOL`).
inline constexpr std::string_view kTolerance = "tolerance";
} // namespace weld

namespace split {
/// false: split by position and normal only (`convert` to PLY, which stores
/// one normal per vertex).
inline constexpr std::string_view kUv = "uv";
} // namespace split

namespace bake {
/// The parameters `aamopt bake` sets from its flags (the rest it leaves at
/// their defaults; output_name and input_dir are the host's, filter.h).
inline constexpr std::string_view kUv = "uv";
inline constexpr std::string_view kResolution = "resolution";
inline constexpr std::string_view kTexelSize = "texel_size";
inline constexpr std::string_view kPadding = "padding";
inline constexpr std::string_view kChartAngle = "chart_angle";
inline constexpr std::string_view kSun = "sun";
inline constexpr std::string_view kPoint = "point";
inline constexpr std::string_view kSky = "sky";
inline constexpr std::string_view kLights = "lights";
inline constexpr std::string_view kAo = "ao";
inline constexpr std::string_view kAoDistance = "ao_distance";
inline constexpr std::string_view kBounces = "bounces";
inline constexpr std::string_view kSamples = "samples";
inline constexpr std::string_view kDenoise = "denoise";
inline constexpr std::string_view kExposure = "exposure";
inline constexpr std::string_view kHdr = "hdr";
} // namespace bake

} // namespace aam::core_filters
