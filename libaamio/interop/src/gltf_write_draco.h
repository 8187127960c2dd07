// glTF writer, part 4: a primitive as a Draco stream
// (KHR_draco_mesh_compression), and an object as a .drc file.
#pragma once

#include "gltf_write_geometry.h"

#include <aam/diagnostics.h>
#include <aam/gltf.h>

#include <map>
#include <string>

namespace aam::gltf_write {

struct DracoStream {
  std::string bytes;
  std::map<std::string, int> attributes; ///< glTF attribute name -> Draco unique id
  size_t points = 0;                     ///< vertices after decoding
  size_t faces = 0;                      ///< triangles after decoding
};

/// Encodes the primitives (one, or an object's all: a .drc) with the
/// quantization `bits`; custom attributes (_AAM_SMOOTHING, _AAM_GROUP) as
/// GENERIC ones, unquantized. `keep_order`: sequential encoding, which keeps
/// the vertices and triangles as they are (needed when an uncompressed
/// fallback shares the accessors); else Edgebreaker.
Status draco_encode(const std::vector<const Primitive*>& primitives, const GltfBits& bits, bool keep_order,
                    DracoStream* out);

} // namespace aam::gltf_write
