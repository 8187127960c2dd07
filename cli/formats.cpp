// Format detection and the keep/lose table of `aamopt convert`.
#include "formats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace aam::cli {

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

const char* known_extensions() {
  return "an .aam, .obj, .ply, .off or .stl extension (any case)";
}

bool format_has_binary(Format format) {
  return format == Format::Aam || format == Format::Ply || format == Format::Stl;
}

namespace {

size_t count_materials(const std::vector<Material>& materials) {
  size_t n = 0;
  for (const Material& m : materials)
    n += 1 + (m.sub_materials ? count_materials(*m.sub_materials) : 0);
  return n;
}

std::string plural(size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

} // namespace

std::vector<std::string> conversion_losses(const Document& doc, Format format) {
  std::vector<std::string> lost;
  if (format == Format::Aam) return lost;

  size_t materials = count_materials(doc.materials);
  bool smoothing = false, uv[2] = {false, false};
  size_t groups = 0, tracks = 0;
  for (const Object& o : doc.objects) {
    groups += o.groups.size();
    tracks += o.tracks.size();
    const Material* m = find_material(doc, o.material_id);
    for (const Group& g : o.groups) {
      const Material* gm = m && m->is_multi() ? group_material(doc, o, g) : m;
      int streams = g.tex_stream_count();
      for (int s = 0; s < streams; ++s)
        uv[texture_layer_of_stream(gm, streams, s)] = true;
      for (const Triangle& t : g.triangles)
        smoothing = smoothing || t.smoothing != 0;
    }
  }
  if (materials > 0) lost.push_back(plural(materials, "material", "materials"));
  // note: OpenMesh's OBJ writer writes halfedge texture coordinates as `vt`;
  // no OpenMesh writer stores per-corner UVs for PLY, OFF or STL.
  if (uv[0] && format != Format::Obj) lost.push_back("UV layer 0");
  if (uv[1]) lost.push_back("UV layer 1 (lighting map)");
  if (smoothing) lost.push_back("smoothing groups");
  if (groups > 1) lost.push_back(plural(groups, "group", "groups") + " (merged into one mesh)");
  if (doc.objects.size() > 1)
    lost.push_back(plural(doc.objects.size(), "object", "objects") + " (merged into one mesh)");
  if (doc.frame_labels.size() > 1) lost.push_back(fmt::format("frames 1..{}", doc.frame_labels.size() - 1));
  if (tracks > 0) lost.push_back(plural(tracks, "animation track", "animation tracks"));
  return lost;
}

const char* formats_help() {
  return "Formats, by extension (any case):\n"
         "  .aam  AAM, text or binary: everything is kept (materials, both UV layers,\n"
         "        smoothing groups, groups, objects, frames, tracks, unknown lines).\n"
         "  .obj  Wavefront OBJ: frame-0 positions as stored (no TM applied), triangles,\n"
         "        UV layer 0 as `vt` (`f v/vt`, one `vt` per distinct UV) and the normals\n"
         "        the smoothing groups give, as `vn` (unless --no-normals).\n"
         "        Lost: materials, UV layer 1 (lighting map), the smoothing masks, groups\n"
         "        and objects (all objects become one mesh), frames 1.., tracks, names.\n"
         "  .ply  PLY, ASCII or --binary: positions, triangles and per-vertex normals\n"
         "        (vertices split where the smoothing groups give a corner another\n"
         "        normal; unless --no-normals). Lost: UV layer 0 too, and all OBJ loses.\n"
         "  .off  OFF: positions and triangles. Lost: as PLY.\n"
         "  .stl  STL, ASCII or --binary: triangles only (corners stored per triangle and\n"
         "        merged by position when read back). Lost: as PLY.\n"
         "  Floats are written with 9 significant digits: every value reads back exactly.\n"
         "  Reading OBJ/PLY/OFF/STL gives one object named after the file, no material\n"
         "  (MatID -1), one group (id 0), smoothing mask 0; polygons are triangulated;\n"
         "  OBJ `vt` and PLY/OFF vertex UVs become UV layer 0; normals, colors, `g`,\n"
         "  `s` and `usemtl` are ignored. A file with no faces is invalid input.\n";
}

} // namespace aam::cli
