// The core plugin: hands the core filters to the host through the same C
// entry point as any third-party plugin (aamopt links none of them), so the
// built-in filters are loaded, version-checked and listed like the rest.
#include "core_filters.h"

using namespace aam::filters;

// note: the order here is irrelevant (the host's registry sorts by id); it
// follows core_filters.h so that a missing registration is easy to spot.
AAM_DECLARE_PLUGIN("core", &cleanup_filter(), &weld_filter(), &compact_filter(), &normals_filter(),
                   &split_filter(), &reorder_filter(), &simplify_filter());
