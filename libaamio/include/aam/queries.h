// aamio — questions about a document that filters, exports and commands
// all ask, answered once with one rule each: bounding boxes and the diagonal
// every percentage refers to, which UV layer a TI: stream addresses, counts,
// and the texture files the materials name.
#pragma once

#include <aam/document.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aam {

/// An axis-aligned box of positions; `empty` until a point is added.
struct Box {
  Vec3 min{}, max{};
  bool empty = true;

  void add(const Vec3& p);
  void add(const Box& b);
  /// The length of the box's diagonal, in double from the float corners;
  /// 0 for an empty box.
  double diagonal() const;
};

/// The box of an object's frame-0 positions, as stored (no TM applied),
/// every V_List entry counted, used or not.
Box object_box(const Object& object);

/// The box of every position of every object in every Full frame, as
/// stored (used or not, no TM applied).
///
/// This is the box of "the bounding-box diagonal" everywhere in aamopt:
/// percentages of filter parameters (weld's tolerance), simplify's
/// max_error and reported error, and the fractions `compare` reports.
Box document_box(const Document& doc);

/// document_box(doc).diagonal().
double document_diagonal(const Document& doc);

/// The UV layer (0 = primary `Tx`, 1 = secondary `TS`, the lighting map) of
/// each of the group's TI: streams, -1 past its stream count; through the
/// group's material (texture_layer_of_stream).
std::array<int, 2> stream_layers(const Document& doc, const Object& object, const Group& group);

/// The index of the group's TI: stream that addresses `layer`, or -1 when it
/// has none.
int layer_stream(const Document& doc, const Object& object, const Group& group, int layer);

/// Which UV layers some group of the document carries: {layer 0, layer 1}.
std::array<bool, 2> uv_layers_used(const Document& doc);

/// Texture vertices (TV_List entries) of all objects.
size_t texture_vertex_count(const Document& doc);

/// Materials and sub-materials at every depth.
size_t material_count(const Document& doc);
/// Sub-materials at every depth (material_count minus the top level).
size_t sub_material_count(const Document& doc);

/// A texture file named by a material (`FN:` of a `Tx: Y` or `TS: Y` block).
struct TextureRef {
  std::string file;        ///< as written after FN:
  std::string material;    ///< "Mat# 0", "Mat# 0 Sub 2", ...
  int layer = 0;           ///< 0 = primary (Tx), 1 = secondary (TS)
  SourcePosition position; ///< of the FN: tag, as the reader recorded it
};

/// Every texture the materials name (a non-empty FN: of a texture slot set
/// to Y), sub-materials depth-first, primary before secondary. No file is
/// looked at: resolve_texture (aamio.h) tells whether one exists.
std::vector<TextureRef> texture_references(const Document& doc);

} // namespace aam
