// The core filters' registrations: each is defined in the filter's own file
// (weld.cpp defines weld_filter(), ...) and listed once by core_plugin.cpp.
#pragma once

#include <aam/filter.h>

namespace aam::filters {

const Filter& cleanup_filter();
const Filter& weld_filter();
const Filter& compact_filter();
const Filter& normals_filter();
const Filter& split_filter();
const Filter& reorder_filter();
const Filter& simplify_filter();

} // namespace aam::filters
