// The `info --json` shape (see info_json.h and docs/cli.md).
#include "info_json.h"

#include "messages.h"

#include <aam/host/json_values.h>

#include <algorithm>

namespace aam::cli {

using Json = nlohmann::ordered_json;
using host::json_float;

namespace {

Json vec3(const Vec3& v) {
  return Json::array({json_float(v.x), json_float(v.y), json_float(v.z)});
}

Json box_json(const Box& box) {
  if (box.empty) return nullptr;
  Json j;
  j["min"] = vec3(box.min);
  j["max"] = vec3(box.max);
  return j;
}

Json color(const std::optional<Color>& c) {
  if (!c) return nullptr;
  return Json::array({json_float(c->r), json_float(c->g), json_float(c->b)});
}

Json opt_float(const std::optional<float>& f) {
  return f ? json_float(*f) : Json(nullptr);
}

template <class T> Json opt(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}

/// Texture references are consumed in the order texture_references made
/// them (materials depth-first, primary before secondary).
class MaterialWriter {
public:
  explicit MaterialWriter(const std::vector<CheckedTexture>& textures) : textures_(textures) {}

  Json materials(const std::vector<Material>& list) {
    Json out = Json::array();
    for (const Material& m : list)
      out.push_back(material(m));
    return out;
  }

private:
  Json texture(const TextureSlot& slot) {
    if (slot.flag != Flag::Yes) return nullptr;
    Json j;
    j["file"] = opt(slot.texture.file);
    j["channel"] = opt(slot.texture.channel);
    bool named = slot.texture.file && !slot.texture.file->empty();
    if (named && next_ < textures_.size())
      j["exists"] = textures_[next_++].exists;
    else
      j["exists"] = nullptr;
    return j;
  }

  Json material(const Material& m) {
    Json j;
    j["id"] = m.id;
    j["name"] = opt(m.name);
    j["class"] = opt(m.class_name);
    j["ambient"] = color(m.ambient);
    j["diffuse"] = color(m.diffuse);
    j["specular"] = color(m.specular);
    j["transparency"] = opt_float(m.transparency);
    j["shininess"] = opt_float(m.shininess);
    j["shading"] = opt(m.shading);
    j["primary_texture"] = texture(m.primary);
    j["secondary_texture"] = texture(m.secondary);
    j["sub_materials"] = m.sub_materials ? materials(*m.sub_materials) : Json(nullptr);
    return j;
  }

  const std::vector<CheckedTexture>& textures_;
  size_t next_ = 0;
};

const char* flag_name(Flag f) {
  return f == Flag::Yes ? "yes" : f == Flag::No ? "no" : nullptr;
}

Json object_json(const Document& doc, const Object& o) {
  Json j;
  j["id"] = o.id;
  j["name"] = o.name;
  j["parent"] = o.parent;
  j["material_id"] = o.material_id;
  j["vertex_count"] = o.positions.size();
  j["texture_vertex_count"] = o.tex_coords.size();
  j["triangle_count"] = o.triangle_count();
  j["group_count"] = o.groups.size();
  j["frame_count"] = 1 + o.frame_positions.size();
  j["color_count"] = o.colors ? Json(o.colors->size()) : Json(nullptr);
  j["skin"] = flag_name(o.skin.flag) ? Json(flag_name(o.skin.flag)) : Json(nullptr);

  const Material* material = find_material(doc, o.material_id);
  bool multi = material && material->is_multi() && !material->sub_materials->empty();
  Json groups = Json::array();
  for (const Group& g : o.groups) {
    Json gj;
    gj["id"] = g.id;
    gj["triangle_count"] = g.triangles.size();
    const int streams = g.tex_stream_count();
    gj["uv_streams"] = streams;
    const std::array<int, 2> stream_layer = stream_layers(doc, o, g);
    Json layers = Json::array();
    for (int s = 0; s < streams; ++s)
      layers.push_back(stream_layer[static_cast<size_t>(s)]);
    gj["uv_layers"] = layers;
    if (multi && g.id >= 0)
      gj["sub_material"] = static_cast<size_t>(g.id) % material->sub_materials->size();
    else
      gj["sub_material"] = nullptr;
    groups.push_back(gj);
  }
  j["groups"] = groups;

  Json tracks = Json::array();
  for (const Track& t : o.tracks)
    tracks.push_back(Json{{"kind", track_tag(t.kind)}, {"key_count", t.key_count()}});
  j["tracks"] = tracks;
  j["bounding_box"] = box_json(object_box(o));
  return j;
}

} // namespace

Json info_json(const Document& doc, const std::vector<CheckedTexture>& textures,
               const std::vector<Diagnostic>& diagnostics) {
  Json j;
  j["schema"] = kInfoSchema;
  j["header"] = doc.header == Header::None ? Json(nullptr) : Json(header_tag(doc.header));
  j["encoding"] = encoding_name(doc.encoding);
  j["line_end"] = line_end_name(doc.line_end);
  j["smoothing_groups_enabled"] = doc.smoothing_groups_enabled;
  j["frame_count"] = doc.frame_count;
  j["animation_mode"] = animation_mode_name(doc.animation_mode);
  j["frame_labels"] = doc.frame_labels;
  j["materials"] = MaterialWriter(textures).materials(doc.materials);

  Json objects = Json::array();
  Box total;
  size_t groups = 0, tracks = 0;
  for (const Object& o : doc.objects) {
    objects.push_back(object_json(doc, o));
    total.add(object_box(o));
    groups += o.groups.size();
    tracks += o.tracks.size();
  }
  j["objects"] = objects;

  Json totals;
  totals["material_count"] = doc.materials.size();
  totals["sub_material_count"] = sub_material_count(doc);
  totals["object_count"] = doc.objects.size();
  totals["vertex_count"] = doc.vertex_count();
  totals["texture_vertex_count"] = texture_vertex_count(doc);
  totals["triangle_count"] = doc.triangle_count();
  totals["group_count"] = groups;
  totals["track_count"] = tracks;
  totals["bounding_box"] = box_json(total);
  j["totals"] = totals;

  Json missing = Json::array();
  for (const CheckedTexture& t : textures)
    if (!t.exists && std::find(missing.begin(), missing.end(), t.ref.file) == missing.end())
      missing.push_back(t.ref.file);
  j["missing_textures"] = missing;

  Json diags = Json::array();
  for (const Diagnostic& d : diagnostics) {
    Json dj;
    dj["severity"] = severity_name(d.severity);
    dj["line"] = d.line;
    dj["column"] = d.column;
    dj["message"] = diagnostic_message(d);
    diags.push_back(dj);
  }
  j["diagnostics"] = diags;
  return j;
}

} // namespace aam::cli
