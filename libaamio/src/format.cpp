// The AAM tag table (see format.h).
#include "format.h"

#include <utility>

namespace aam::detail {

namespace {

struct TagSpelling {
  Tag tag;
  std::string_view text;
};

// Canonical spellings. Order does not matter; lookups are by text.
constexpr TagSpelling kTags[] = {
    {Tag::OpenBrace, "{"},
    {Tag::CloseBrace, "}"},
    {Tag::Binary, "BINARY"},
    {Tag::HeaderMesh, "AAM_MESH"},
    {Tag::HeaderMeshMultiframe, "AAM_MESH_MULTIFRAME"},
    {Tag::HeaderCharacter, "AAM_CHARACTER"},
    {Tag::HeaderAvatar, "AAM_AVATAR"},
    {Tag::Materials, "MATERIALS"},
    {Tag::MatCount, "MatCount:"},
    {Tag::MatNumber, "Mat#"},
    {Tag::EndMaterials, "ENDMATERIALS"},
    {Tag::Geometry, "GEOMETRY"},
    {Tag::NObj, "NObj:"},
    {Tag::NFrames, "NFrames:"},
    {Tag::AnimationMode, "Animation_mode:"},
    {Tag::Frame, "Frame:"},
    {Tag::EndGeometry, "ENDGEOMETRY"},
    {Tag::Shaders, "SHADERS"},
    {Tag::EndShaders, "ENDSHADERS"},
    {Tag::Name, "Name:"},
    {Tag::Class, "Class:"},
    {Tag::NSubs, "NSubs:"},
    {Tag::Sub, "Sub"},
    {Tag::Ambient, "Am:"},
    {Tag::Diffuse, "Di:"},
    {Tag::Specular, "Sp:"},
    {Tag::Transparency, "Tr:"},
    {Tag::Shininess, "Sh:"},
    {Tag::WireSize, "WS:"},
    {Tag::PrimaryTexture, "Tx:"},
    {Tag::SecondaryTexture, "TS:"},
    {Tag::FileName, "FN:"},
    {Tag::Filtering, "Fi:"},
    {Tag::Channel, "Ch:"},
    {Tag::Intensity, "In:"},
    {Tag::UAngle, "UA:"},
    {Tag::VAngle, "VA:"},
    {Tag::WAngle, "WA:"},
    {Tag::UOffset, "UO:"},
    {Tag::VOffset, "VO:"},
    {Tag::UTiling, "UT:"},
    {Tag::VTiling, "VT:"},
    {Tag::Obj, "Obj:"},
    {Tag::Par, "Par:"},
    {Tag::Piv, "Piv:"},
    {Tag::Mir, "Mir:"},
    {Tag::TM, "TM:"},
    {Tag::MatID, "MatID:"},
    {Tag::UserProp, "UserProp:"},
    {Tag::VList, "V_List:"},
    {Tag::Skin, "SKIN:"},
    {Tag::CList, "C_List:"},
    {Tag::TVList, "TV_List:"},
    {Tag::IList, "I_List:"},
    {Tag::NewGroup, "NEWGROUP:"},
    {Tag::I, "I:"},
    {Tag::TI, "TI:"},
    {Tag::EndGroup, "ENDGROUP"},
    {Tag::AnimCtrl, "Anim_Ctrl:"},
    {Tag::PsBez, "PsBez:"},
    {Tag::RtBez, "RtBez:"},
    {Tag::ScBez, "ScBez:"},
    {Tag::PsSam, "PsSam:"},
    {Tag::RtSam, "RtSam:"},
    {Tag::ScSam, "ScSam:"},
    {Tag::RtTcb, "RtTcb:"},
    {Tag::RtIPA, "RtIPA:"},
    // Spellings that are not canonical but are read as the same tag.
    {Tag::VList, "V List:"},
    {Tag::TVList, "TV List:"},
    {Tag::IList, "I List:"},
    {Tag::AnimCtrl, "Anim Ctrl:"},
    {Tag::AnimationMode, "Animation mode:"},
};

} // namespace

std::string_view tag_text(Tag tag) {
  for (const TagSpelling& t : kTags)
    if (t.tag == tag) return t.text; // the first entry of a tag is canonical
  return {};
}

Tag tag_from_token(std::string_view token) {
  if (token.empty()) return Tag::Unknown;
  for (const TagSpelling& t : kTags)
    if (t.text == token) return t.tag;
  return Tag::Unknown;
}

Tag tag_from_spaced(std::string_view first, std::string_view second) {
  static constexpr std::pair<std::string_view, std::string_view> kSpaced[] = {
      {"V", "List:"}, {"TV", "List:"}, {"I", "List:"}, {"Anim", "Ctrl:"}, {"Animation", "mode:"}};
  static constexpr Tag kJoined[] = {Tag::VList, Tag::TVList, Tag::IList, Tag::AnimCtrl, Tag::AnimationMode};
  for (size_t i = 0; i < std::size(kSpaced); ++i)
    if (kSpaced[i].first == first && kSpaced[i].second == second) return kJoined[i];
  return Tag::Unknown;
}

} // namespace aam::detail
