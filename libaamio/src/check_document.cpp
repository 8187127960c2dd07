// The invariants the writer relies on (see check_document in aamio.h).
// Documents from the reader always hold them; filters and importers can
// break them, and write_file refuses such a document instead of writing a
// file XVR would misread.
#include <aam/aamio.h>

#include <cmath>

namespace aam {

namespace {

bool has_line_break(const std::string& s) {
  return s.find_first_of("\r\n") != std::string::npos;
}

/// The reader rejects NaN and infinity, so the writer must not write them.
bool all_finite(const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
template <class T> bool all_finite(const std::vector<T>& v) {
  static_assert(sizeof(T) % sizeof(float) == 0);
  return all_finite(reinterpret_cast<const float*>(v.data()), v.size() * (sizeof(T) / sizeof(float)));
}
bool finite(const std::optional<float>& f) {
  return !f || std::isfinite(*f);
}
bool finite(const std::optional<Color>& c) {
  return !c || all_finite(&c->r, 3);
}

std::string check_material(const Material& m, const std::string& path) {
  for (const std::optional<std::string>* s : {&m.name, &m.class_name, &m.shading})
    if (*s && has_line_break(**s)) return path + ": a name or class holds a line break";
  if (!finite(m.ambient) || !finite(m.diffuse) || !finite(m.specular) || !finite(m.transparency) ||
      !finite(m.shininess) || !finite(m.wire_size))
    return path + ": a color or number is not finite";
  for (const TextureSlot* slot : {&m.primary, &m.secondary}) {
    if (slot->flag != Flag::Yes) continue;
    const Texture& t = slot->texture;
    for (const std::optional<float>* f : {&t.intensity, &t.u_angle, &t.v_angle, &t.w_angle, &t.u_offset,
                                          &t.v_offset, &t.u_tiling, &t.v_tiling})
      if (!finite(*f)) return path + ": a texture number is not finite";
    for (const std::optional<std::string>* s : {&slot->texture.file, &slot->texture.filtering})
      if (*s && has_line_break(**s)) return path + ": a texture field holds a line break";
  }
  if (m.sub_materials)
    for (size_t i = 0; i < m.sub_materials->size(); ++i) {
      std::string r =
          check_material((*m.sub_materials)[i], path + ".sub_materials[" + std::to_string(i) + "]");
      if (!r.empty()) return r;
    }
  return {};
}

} // namespace

std::string check_document(const Document& doc) {
  for (size_t i = 0; i < doc.materials.size(); ++i) {
    std::string r = check_material(doc.materials[i], "materials[" + std::to_string(i) + "]");
    if (!r.empty()) return r;
  }
  const bool full = doc.animation_mode == AnimationMode::Full;
  if (doc.frame_labels.empty()) return "the document has no frame";
  if (!full && doc.frame_labels.size() != 1) return "only Full animation has more than one frame";
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object& o = doc.objects[i];
    const std::string p = "objects[" + std::to_string(i) + "] (" + o.name + ")";
    if (has_line_break(o.name) || (o.user_prop && has_line_break(*o.user_prop)))
      return p + ": the name or UserProp holds a line break";
    if (o.material_id != -1 && !find_material(doc, o.material_id))
      return p + ": MatID " + std::to_string(o.material_id) + " names no material";
    if (o.frame_positions.size() + 1 != doc.frame_labels.size())
      return p + ": " + std::to_string(o.frame_positions.size() + 1) +
             " frames of positions, the document has " + std::to_string(doc.frame_labels.size());
    for (const std::vector<Vec3>& f : o.frame_positions) {
      if (f.size() != o.positions.size()) return p + ": a frame has a different vertex count";
      if (!all_finite(f)) return p + ": a frame position is not finite";
    }
    if (!all_finite(o.positions) || !all_finite(o.tex_coords) || !all_finite(o.normals) ||
        (o.colors && !all_finite(*o.colors)))
      return p + ": a position, texture coordinate or color is not finite";
    if ((o.pivot && !all_finite(o.pivot->data(), 7)) || (o.transform && !all_finite(o.transform->data(), 15)))
      return p + ": Piv: or TM: is not finite";
    const size_t nv = o.positions.size(), nt = o.tex_coords.size();
    const Material* material = find_material(doc, o.material_id);
    for (size_t g = 0; g < o.groups.size(); ++g) {
      const Group& grp = o.groups[g];
      const std::string q = p + ".groups[" + std::to_string(g) + "]";
      // As the reader: a multi-material needs sub-materials, and a group id
      // must not be negative (XVR wraps ids >= NSubs, not negative ones).
      if (material && material->is_multi()) {
        if (material->sub_materials->empty()) return q + ": its multi-material has no sub-materials";
        if (grp.id < 0) return q + ": negative id " + std::to_string(grp.id) + " on a multi-material";
      }
      if (!grp.tex[0].empty() && grp.tex[0].size() != grp.triangles.size())
        return q + ": tex[0] does not have one entry per triangle";
      if (!grp.tex[1].empty() && grp.tex[1].size() != grp.triangles.size())
        return q + ": tex[1] does not have one entry per triangle";
      if (grp.tex[0].empty() && !grp.tex[1].empty()) return q + ": tex[1] is set without tex[0]";
      for (const Triangle& t : grp.triangles)
        for (uint32_t v : t.v)
          if (v >= nv) return q + ": vertex index " + std::to_string(v) + " >= " + std::to_string(nv);
      for (int s = 0; s < 2; ++s)
        for (const TexTriangle& t : grp.tex[s])
          for (uint32_t v : t)
            if (v >= nt) return q + ": texture index " + std::to_string(v) + " >= " + std::to_string(nt);
      if (!grp.normal_indices.empty() && grp.normal_indices.size() != grp.triangles.size())
        return q + ": normal_indices does not have one entry per triangle";
      for (const auto& t : grp.normal_indices)
        for (uint32_t v : t)
          if (v >= o.normals.size())
            return q + ": normal index " + std::to_string(v) + " >= " + std::to_string(o.normals.size());
    }
    for (const Track& t : o.tracks) {
      const size_t floats = static_cast<size_t>(track_floats_per_key(t.kind));
      if (t.values.size() != t.frames.size() * floats) return p + ": a track has the wrong number of values";
      if (!all_finite(t.values)) return p + ": a track value is not finite";
      if (track_has_flag(t.kind) ? t.flags.size() != t.frames.size() : !t.flags.empty())
        return p + ": a track has the wrong number of flags";
    }
    if (!o.tracks.empty() && o.anim_ctrl != Flag::Yes) return p + ": tracks without Anim_Ctrl: Y";
  }
  return {};
}

} // namespace aam
