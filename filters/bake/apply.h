// Wiring a bake into the document: the layer-1 UVs and `TI:` streams, and
// the materials' `TS: Y` blocks that name the pages.
#pragma once

#include "geometry.h"
#include "uv_layer.h"

#include <aam/document.h>

#include <cstddef>

namespace aam::filters::baker {

struct ApplyStats {
  size_t materials_cloned = 0;   ///< copies made because objects sharing a material landed on different pages
  size_t materials_added = 0;    ///< white lightmap materials for objects without one
  size_t uv_streams_dropped = 0; ///< layer-0 streams of groups whose material draws no Tx (unused by XVR)
  /// Objects whose charts landed on several pages where one material could
  /// name only one: their groups were split by page and they got a new
  /// multi-material (one sub-material per material and page).
  size_t objects_split = 0;
};

/// Writes `layer` into `doc` (see bake.h for what the document gets).
/// Objects with kept UVs keep their streams and texture vertices; the
/// others get their layer-1 texture vertices appended to TV_List (corners
/// with equal UVs sharing one entry) and their streams rebuilt for the
/// material they end with: layer 0 as it was when the material draws `Tx`,
/// then layer 1. An object on several pages whose material cannot name them
/// all has its groups split by page and a new multi-material. Only the
/// materials and objects the bake lights change.
ApplyStats apply_layer(Document* doc, const BakeScene& scene, const UvLayer& layer);

} // namespace aam::filters::baker
