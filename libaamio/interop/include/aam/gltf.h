// aamio interop — glTF 2.0 out and in (.glb, .gltf), plain, quantized,
// Draco- (KHR_draco_mesh_compression) or meshopt- (EXT_meshopt_compression)
// compressed. The mapping (docs/gltf.md has it in full):
//
//   object        -> node (its name) with one mesh; character hierarchy
//                    (Par) -> node children. TM / pivot / Mir are NOT
//                    applied (AAM.md: positions may be local or world, the
//                    file does not say): positions go out as stored, the
//                    values in node extras AAM_TM (15), AAM_pivot (7),
//                    AAM_mirror
//   Full frames   -> one POSITION morph target per frame (displacement from
//                    frame 0) and an animation "frames" with STEP samplers
//                    of the weights at (label - first label) / fps
//   group         -> primitive, one per material / sub-material
//   Di, Tr        -> pbrMetallicRoughness.baseColorFactor (alpha blend when
//                    transparent); Tx -> baseColorTexture on TEXCOORD_0
//   TS (lighting map) -> TEXCOORD_1 and the material's MOZ_lightmap
//                    extension {"index": texture, "texCoord": 1}
//   UV layer 0, 1 -> TEXCOORD_0, TEXCOORD_1 (both always kept)
//   normals       -> NORMAL (the document's normals: run the normals filter
//                    first for smoothing-group normals)
//   smoothing mask of a triangle -> _AAM_SMOOTHING, VEC2 UNSIGNED_SHORT
//                    (low 16 bits, high 16 bits), equal on the triangle's
//                    three vertices (vertices are split where masks differ)
//   group id of a triangle -> _AAM_GROUP, SCALAR UNSIGNED_SHORT, the same way,
//                    holding the id as 16-bit two's complement: real files
//                    have NEWGROUP: -1, written as 65535; read it back as
//                    int16_t(value) (ids -32768..32767)
//   a group with only the lighting-map layer (TS without Tx): glTF needs
//                    TEXCOORD_0 wherever TEXCOORD_1 is, so TEXCOORD_0 is a
//                    copy of TEXCOORD_1 and the primitive has extras
//                    {"AAM_uv0_absent": true}: drop TEXCOORD_0 on the way back
//   quantized output (--quantize, --meshopt): positions are integers on a
//                    grid whose translation/scale is on the node holding the
//                    mesh; an object with child objects holds its mesh on an
//                    extra child node of the same name (so the children do
//                    not inherit the dequantization transform)
//
// so that glTF -> AAM gives back the masks and groups exactly; without
// _AAM_SMOOTHING the reader rebuilds smoothing groups from the normals.
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <string>
#include <string_view>
#include <vector>

namespace aam {

enum class GltfCompression { None, Quantize, Draco, Meshopt };

/// Quantization bits (Quantize, Draco, Meshopt). The writer raises `uv` to
/// at least log2(the largest lighting-map resolution it can see) + 2 only
/// when told the resolution (lightmap_resolution), so that lightmap texels
/// do not bleed.
struct GltfBits {
  int position = 14;
  int uv = 12;
  int normal = 10;
};

struct GltfWriteOptions {
  bool binary = true; ///< .glb; false: .gltf JSON with the buffer as a data: URI
  GltfCompression compression = GltfCompression::None;
  GltfBits bits;
  bool draco_fallback = false;   ///< Draco: also an uncompressed copy (extensionsUsed, not Required)
  int lightmap_resolution = 0;   ///< 0: unknown
  std::string generator_version; ///< asset.generator is "aamopt " + this
  /// Full frames become morph targets with a STEP animation; frame k plays
  /// at (its label - the first label) / this, in seconds (3ds Max's default
  /// rate: AAM files do not say theirs).
  double frames_per_second = 30.0;
  /// Where the materials' texture files (FN) are looked up, as XVR does
  /// (IN's directory; names without case, backslashes as separators). A
  /// PNG or JPEG found there is embedded (a bufferView: the .glb or .gltf is
  /// self-contained, as a browser or a DCC tool needs it); one that is
  /// missing or in another format (BMP, TGA: glTF takes PNG and JPEG only)
  /// is left out of its material, which then shows its Di colour, and said
  /// in `notes`. Empty: no texture is looked up, so none is written.
  std::string texture_directory;
};

/// A file written beside the main output (a .drc per object, an embedded
/// image read back): a plain file name and its bytes.
struct GltfSideFile {
  std::string name;
  std::string bytes;
};

/// AAM -> glTF: `*out` gets the .glb or .gltf bytes. Deterministic (no
/// clock). With `drc_files` non-null and Draco compression, one .drc per
/// object is added there (what Debian's draco_decoder reads).
/// With `notes` non-null, what was left out (textures) is added there, one
/// line each.
Status write_gltf(const Document& doc, const GltfWriteOptions& options, std::string* out,
                  std::vector<GltfSideFile>* drc_files = nullptr, std::vector<std::string>* notes = nullptr);

struct GltfReadOptions {
  /// Name used in messages (FILE: byte N: ... or FILE: JSON path: ...).
  std::string path;
};

/// glTF -> AAM: a mesh document (positions with node transforms applied),
/// materials, both UV sets, smoothing masks (exact from _AAM_SMOOTHING,
/// else rebuilt from the normals), textures referenced by file name;
/// embedded images go to `images` (to be written beside the output).
/// InvalidInput naming the byte offset or JSON path for bad input, never
/// an allocation sized by a count the file merely claims.
Status read_gltf(std::string_view bytes, const GltfReadOptions& options, Document* doc,
                 std::vector<GltfSideFile>* images = nullptr);

} // namespace aam
