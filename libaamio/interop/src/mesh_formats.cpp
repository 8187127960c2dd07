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
  return std::nullopt;
}

const char* format_name(Format format) {
  switch (format) {
  case Format::Aam: return "AAM";
  case Format::Obj: return "OBJ";
  case Format::Ply: return "PLY";
  case Format::Off: return "OFF";
  case Format::Stl: return "STL";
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
  }
  return "aam";
}

const char* known_extensions() {
  return "an .aam, .obj, .ply, .off or .stl extension (any case)";
}

bool format_has_binary(Format format) {
  return format == Format::Aam || format == Format::Ply || format == Format::Stl;
}

bool format_has_normals(Format format) {
  return format == Format::Obj || format == Format::Ply;
}

namespace {

std::string counted(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

} // namespace

std::vector<std::string> conversion_losses(const Document& doc, Format format) {
  std::vector<std::string> lost;
  if (format == Format::Aam) return lost;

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
