// Which texture layer each TI: stream of a group addresses, for the filters
// that carry UVs per corner (split, simplify).
#pragma once

#include <aam/aamio.h>
#include <aam/document.h>

#include <array>

namespace aam::filters {

/// The layer (0 = Tx, 1 = TS) of each of `g`'s TI: streams, -1 past its
/// stream count; through its material (texture_layer_of_stream).
inline std::array<int, 2> stream_layers(const Document& doc, const Object& o, const Group& g) {
  const int streams = g.tex_stream_count();
  const Material* material = group_material(doc, o, g);
  std::array<int, 2> layer{-1, -1};
  for (int s = 0; s < streams; ++s)
    layer[static_cast<size_t>(s)] = texture_layer_of_stream(material, streams, s);
  return layer;
}

} // namespace aam::filters
