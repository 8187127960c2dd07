// Filters described for people (`aamopt filters`, `aamopt help FILTER`),
// MeshLab-style: id and name, category, description, and each parameter
// with its type, default, range or choices and help sentence.
#pragma once

#include "host/filter_registry.h"

#include <string>

namespace aam::cli {

/// The block for one filter, lines indented by two spaces under a first line
/// `id: Name [category] (plugin P)`. `library` adds the library path.
std::string describe_filter(const host::RegisteredFilter& filter, bool library);

/// "percentage, default 0, range 0..100" for a parameter (no name, no help).
std::string describe_param(const ParamSpec& param);

/// `text` wrapped at `width` columns, each line prefixed by `indent`.
std::string wrap(const std::string& text, const std::string& indent, size_t width = 100);

} // namespace aam::cli
