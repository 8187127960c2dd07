// The lightmap UV layer of a bake: which objects keep their own layer-1
// UVs and which get generated ones (atlas.h), and the layout both give.
#pragma once

#include "../bake.h"
#include "atlas.h"
#include "geometry.h"
#include "layout.h"

#include <aam/document.h>

#include <string>
#include <vector>

namespace aam::filters::baker {

/// Per object: kept UVs or generated, and its report line.
struct ObjectLayer {
  bool kept = false;
  /// Kept: one image per material its groups use (the key names the
  /// material: "m<ID>" or "m<ID>s<SUB>", "none" without one). Generated:
  /// the atlas page.
  std::vector<uint32_t> pages;
  AtlasStats stats; ///< generated: the atlas's; kept: triangles and pages only
};

/// One kept image: which material it is for (by its key).
struct KeptImage {
  std::string key;
  const Material* material = nullptr; ///< the group material (nullptr: none)
};

struct UvLayer {
  Layout layout;
  std::vector<ObjectLayer> objects;
  std::vector<KeptImage> kept_images; ///< pages [generated_pages, pages) of the layout
  uint32_t generated_pages = 0;
  AtlasStats atlas; ///< of the generated part
};

/// Decides and lays out the layer. Pages: the generated ones first
/// (`<stem>_lm<page>.png`), then one per material of kept UVs
/// (`<stem>_lm_<key>.png`). InvalidInput (uv Keep) naming the object and the
/// first problem when kept UVs are not valid for baking.
Status make_uv_layer(const Document& doc, const BakeScene& scene, const BakeOptions& options,
                     const std::string& stem, UvLayer* out, Progress* progress);

} // namespace aam::filters::baker
