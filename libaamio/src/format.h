// The AAM format's vocabulary, shared by the reader and the writer so that
// they cannot drift: tags and their accepted spellings, the binary marker
// and record layouts, and the smallest size of each list item (used to
// reject counts a file cannot hold before anything is allocated).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace aam::detail {

enum class Tag : uint8_t {
  Unknown,
  // structure
  OpenBrace,
  CloseBrace,
  Binary,
  HeaderMesh,
  HeaderMeshMultiframe,
  HeaderCharacter,
  HeaderAvatar,
  Materials,
  MatCount,
  MatNumber, // Mat#
  EndMaterials,
  Geometry,
  NObj,
  NFrames,
  AnimationMode,
  Frame,
  EndGeometry,
  Shaders,
  EndShaders,
  // material
  Name,
  Class,
  NSubs,
  Sub,
  Ambient,
  Diffuse,
  Specular,
  Transparency,
  Shininess, // Sh: (a float, or the 3ds Max shading type)
  WireSize,
  PrimaryTexture,   // Tx:
  SecondaryTexture, // TS:
  // texture block
  FileName,
  Filtering,
  Channel,
  Intensity,
  UAngle,
  VAngle,
  WAngle,
  UOffset,
  VOffset,
  UTiling,
  VTiling,
  // object
  Obj,
  Par,
  Piv,
  Mir,
  TM,
  MatID,
  UserProp,
  VList,
  Skin,
  CList,
  TVList,
  IList,
  NewGroup,
  I,
  TI,
  EndGroup,
  AnimCtrl,
  // tracks (same order as TrackKind)
  PsBez,
  RtBez,
  ScBez,
  PsSam,
  RtSam,
  ScSam,
  RtTcb,
  RtIPA,
};

/// The canonical spelling the writer uses (with its colon where it has one).
std::string_view tag_text(Tag tag);

/// Recognizes a single token as a tag ("V_List:", "Mat#", "{"). Spaced
/// spellings ("V List:") are joined by the reader before calling this.
Tag tag_from_token(std::string_view token);

/// First halves of the spaced spellings the source document uses:
/// "V List:", "TV List:", "I List:", "Anim Ctrl:", "Animation mode:".
/// Returns the joined tag when `first` + `second` is one, else Unknown.
Tag tag_from_spaced(std::string_view first, std::string_view second);

// Canonical field order of each block, numbered from 1: the writer emits
// fields in this order, and an opaque line with ExtraLine::after == k right
// after the slot k (0 = before the first field). The reader sets `after` to
// the slot of the last field it read, which is always a field the writer
// writes, so the anchor is the same after any number of round trips.
enum MaterialField : uint32_t {
  kMatName = 1,
  kMatClass,
  kMatSubs,
  kMatAmbient,
  kMatDiffuse,
  kMatSpecular,
  kMatTransparency,
  kMatShininess,
  kMatWireSize,
  kMatShading,
  kMatPrimary,
  kMatSecondary,
  kMatSlotCount = kMatSecondary
};
enum TextureField : uint32_t {
  kTexFile = 1,
  kTexFiltering,
  kTexChannel,
  kTexIntensity,
  kTexUAngle,
  kTexVAngle,
  kTexWAngle,
  kTexUOffset,
  kTexVOffset,
  kTexUTiling,
  kTexVTiling,
  kTexSlotCount = kTexVTiling
};
// MatID, V_List, TV_List and I_List are always written, so they always count
// as present.
enum ObjectField : uint32_t {
  kObjPivot = 1,
  kObjMirror,
  kObjTransform,
  kObjMaterial,
  kObjUserProp,
  kObjPositions,
  kObjSkin,
  kObjColors,
  kObjTexCoords,
  kObjGroups,
  kObjAnimation,
  kObjSlotCount = kObjAnimation
};
// Document::extras positions (see document.h).
enum DocumentPosition : uint32_t {
  kDocHeader = 0,
  kDocMaterials,
  kDocGeometryLine,
  kDocObjectCount,
  kDocFrameCount,
  kDocAnimationMode,
  kDocFrames,
  kDocEnd,
};

// The binary encoding is little-endian; the reader and writer copy records
// straight into and out of the document's arrays.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "binary AAM I/O assumes a little-endian host");

inline constexpr std::string_view kBinaryMarker = "BINARY";

// Binary records (AAM.md, "What real files show"): positions n x 3 float32,
// texture vertices m x 2 float32, little-endian, right after the count line;
// a triangle is "I: " + 4 int32, each texture layer "\nTI: " + 3 int32.
inline constexpr std::string_view kBinaryTriangleTag = "I: ";
inline constexpr std::string_view kBinaryTexTag = "\nTI: ";
inline constexpr size_t kBinaryTriangleBytes = 16;
inline constexpr size_t kBinaryTexBytes = 12;

// Smallest text each list item can take, separators included: a vertex is
// at least "0 0 0" plus a separator, a texture vertex "0 0", a triangle
// "I: 0 0 0 0" (tag and four one-digit numbers). A count times this above the
// bytes left is a lie, rejected before allocation.
inline constexpr size_t kMinTextBytesPerFloat = 2;
inline constexpr size_t kMinTextBytesPerTriangle = 10;
inline constexpr size_t kMinBytesPerMaterial = 6; // "Mat# 0"
inline constexpr size_t kMinBytesPerObject = 10;  // "Obj: 0\nPar:"

} // namespace aam::detail
