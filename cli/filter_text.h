// Filters described for people (`aamopt filters`, `aamopt help FILTER`),
// MeshLab-style: id and name, category, description, and each parameter
// with its type, default, range or choices and help sentence.
#pragma once

#include <aam/host/filter_registry.h>

#include <string>

namespace aam::cli {

/// The block for one filter, lines indented by two spaces under a first line
/// `id: Name [category] (plugin P)`. `detail` adds the library path and the
/// outputs the filter reports.
std::string describe_filter(const host::RegisteredFilter& filter, bool detail);

/// Every filter of the registry as Markdown (docs/filters.md): per filter
/// its description, a table of parameters and a table of outputs.
std::string filters_markdown(const host::FilterRegistry& registry);

/// "percentage, default 0, range 0..100" for a parameter (no name, no help).
std::string describe_param(const ParamSpec& param);

} // namespace aam::cli
