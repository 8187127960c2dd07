// The core plugin: hands the core filters to the host through the same C
// entry point as any third-party plugin (aamopt links none of them), so the
// built-in filters are loaded, version-checked and listed like the rest.
#include "core_filters.h"

namespace {

const aam::Filter* const kCoreFilters[] = {
#define AAM_CORE_FILTER(id) &aam::filters::id##_filter(),
#include "core_filters.def"
#undef AAM_CORE_FILTER
};

} // namespace

AAM_DECLARE_PLUGIN_TABLE("core", kCoreFilters)
