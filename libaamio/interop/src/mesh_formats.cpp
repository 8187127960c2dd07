// Format detection and what each format keeps (see aam/mesh_formats.h).
#include <aam/mesh_formats.h>
#include <aam/queries.h>

#include <algorithm>
#include <cctype>

namespace aam {

std::optional<Format> format_from_path(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::nullopt;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "aam") return Format::Aam;
  if (ext == "obj") return Format::Obj;
  if (ext == "ply") return Format::Ply;
  if (ext == "off") return Format::Off;
  if (ext == "stl") return Format::Stl;
  if (ext == "glb") return Format::Glb;
  if (ext == "gltf") return Format::Gltf;
  return std::nullopt;
}

const char* format_name(Format format) {
  switch (format) {
  case Format::Aam: return "AAM";
  case Format::Obj: return "OBJ";
  case Format::Ply: return "PLY";
  case Format::Off: return "OFF";
  case Format::Stl: return "STL";
  case Format::Glb: return "glTF binary";
  case Format::Gltf: return "glTF";
  }
  return "?";
}

const char* format_key(Format format) {
  switch (format) {
  case Format::Aam: return "aam";
  case Format::Obj: return "obj";
  case Format::Ply: return "ply";
  case Format::Off: return "off";
  case Format::Stl: return "stl";
  case Format::Glb: return "glb";
  case Format::Gltf: return "gltf";
  }
  return "aam";
}

const char* known_extensions() {
  return "an .aam, .obj, .ply, .off, .stl, .glb or .gltf extension (any case)";
}

bool format_has_binary(Format format) {
  return format == Format::Aam || format == Format::Ply || format == Format::Stl;
}

bool format_has_normals(Format format) {
  return format == Format::Obj || format == Format::Ply || format == Format::Glb || format == Format::Gltf;
}

namespace {

std::string counted(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

} // namespace

/// What glTF output drops (docs/gltf.md): what the writer does not map yet
/// and what glTF has no place for.
std::vector<std::string> gltf_losses(const Document& doc) {
  std::vector<std::string> lost;
  size_t tracks = 0, colored = 0, transforms = 0;
  for (const Object& o : doc.objects) {
    tracks += o.tracks.size();
    colored += o.colors.has_value();
    transforms += o.transform.has_value() || o.pivot.has_value();
  }
  // note: Full frames go out as morph targets (with a STEP animation).
  if (doc.frame_labels.size() > 1 && doc.animation_mode != AnimationMode::Full)
    lost.push_back("frames 1.." + std::to_string(doc.frame_labels.size() - 1));
  if (tracks > 0) lost.push_back(counted(tracks, "animation track", "animation tracks"));
  if (transforms > 0)
    lost.push_back(counted(transforms, "object's TM/pivot", "objects' TM/pivot") +
                   " as transforms (positions kept as stored; the values go to node extras)");
  if (colored > 0) lost.push_back("vertex colours (C_List)");
  if (material_count(doc) > 0)
    lost.push_back("material fields glTF has no place for (Am, Sp, texture tiling and offsets)");
  return lost;
}

std::vector<std::string> conversion_losses(const Document& doc, Format format) {
  std::vector<std::string> lost;
  if (format == Format::Aam) return lost;
  if (format == Format::Glb || format == Format::Gltf) return gltf_losses(doc);

  const size_t materials = material_count(doc);
  const std::array<bool, 2> uv = uv_layers_used(doc);
  bool smoothing = false;
  size_t groups = 0, tracks = 0;
  for (const Object& o : doc.objects) {
    groups += o.groups.size();
    tracks += o.tracks.size();
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        smoothing = smoothing || t.smoothing != 0;
  }
  if (materials > 0) lost.push_back(counted(materials, "material", "materials"));
  // note: the OBJ writer keeps layer 0 as `vt`; none of the others stores
  // per-corner UVs.
  if (uv[0] && format != Format::Obj) lost.push_back("UV layer 0");
  if (uv[1]) lost.push_back("UV layer 1 (lighting map)");
  if (smoothing) lost.push_back("smoothing groups");
  if (groups > 1) lost.push_back(counted(groups, "group", "groups") + " (merged into one mesh)");
  if (doc.objects.size() > 1)
    lost.push_back(counted(doc.objects.size(), "object", "objects") + " (merged into one mesh)");
  if (doc.frame_labels.size() > 1) lost.push_back("frames 1.." + std::to_string(doc.frame_labels.size() - 1));
  if (tracks > 0) lost.push_back(counted(tracks, "animation track", "animation tracks"));
  return lost;
}

} // namespace aam
