// The core filters as Filter objects (for the core plugin and the tests):
// `const Filter& weld_filter()`, ... one per line of core_filters.def, each
// defined in the filter's own file.
#pragma once

#include <aam/filter.h>

namespace aam::filters {

#define AAM_CORE_FILTER(id) const Filter& id##_filter();
#include "core_filters.def"
#undef AAM_CORE_FILTER

} // namespace aam::filters
