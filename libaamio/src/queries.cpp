// Document queries (see aam/queries.h).
#include <aam/aamio.h>
#include <aam/queries.h>

#include <algorithm>
#include <cmath>

namespace aam {

void Box::add(const Vec3& p) {
  if (empty) {
    min = max = p;
    empty = false;
    return;
  }
  min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
  max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
}

void Box::add(const Box& b) {
  if (b.empty) return;
  add(b.min);
  add(b.max);
}

double Box::diagonal() const {
  if (empty) return 0.0;
  const double dx = double(max.x) - double(min.x);
  const double dy = double(max.y) - double(min.y);
  const double dz = double(max.z) - double(min.z);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

Box object_box(const Object& object) {
  Box box;
  for (const Vec3& p : object.positions)
    box.add(p);
  return box;
}

Box document_box(const Document& doc) {
  Box box;
  for (const Object& o : doc.objects) {
    box.add(object_box(o));
    for (const std::vector<Vec3>& frame : o.frame_positions)
      for (const Vec3& p : frame)
        box.add(p);
  }
  return box;
}

double document_diagonal(const Document& doc) {
  return document_box(doc).diagonal();
}

std::array<int, 2> stream_layers(const Document& doc, const Object& object, const Group& group) {
  const int streams = group.tex_stream_count();
  const Material* material = group_material(doc, object, group);
  std::array<int, 2> layer{-1, -1};
  for (int s = 0; s < streams; ++s)
    layer[static_cast<size_t>(s)] = texture_layer_of_stream(material, streams, s);
  return layer;
}

int layer_stream(const Document& doc, const Object& object, const Group& group, int layer) {
  const std::array<int, 2> layers = stream_layers(doc, object, group);
  for (int s = 0; s < 2; ++s)
    if (layers[static_cast<size_t>(s)] == layer) return s;
  return -1;
}

std::array<bool, 2> uv_layers_used(const Document& doc) {
  std::array<bool, 2> used{false, false};
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      for (int layer : stream_layers(doc, o, g))
        if (layer >= 0) used[static_cast<size_t>(layer)] = true;
  return used;
}

size_t texture_vertex_count(const Document& doc) {
  size_t n = 0;
  for (const Object& o : doc.objects)
    n += o.tex_coords.size();
  return n;
}

namespace {

size_t count_all(const std::vector<Material>& list) {
  size_t n = 0;
  for (const Material& m : list)
    n += 1 + (m.sub_materials ? count_all(*m.sub_materials) : 0);
  return n;
}

void collect_textures(const std::vector<Material>& materials, const std::string& prefix, bool top,
                      std::vector<TextureRef>& out) {
  for (const Material& m : materials) {
    const std::string label = top ? "Mat# " + std::to_string(m.id) : prefix + " Sub " + std::to_string(m.id);
    const TextureSlot* slots[2] = {&m.primary, &m.secondary};
    for (int layer = 0; layer < 2; ++layer) {
      const TextureSlot& slot = *slots[layer];
      if (slot.flag == Flag::Yes && slot.texture.file && !slot.texture.file->empty())
        out.push_back({*slot.texture.file, label, layer, slot.texture.file_position});
    }
    if (m.sub_materials) collect_textures(*m.sub_materials, label, false, out);
  }
}

} // namespace

size_t material_count(const Document& doc) {
  return count_all(doc.materials);
}

size_t sub_material_count(const Document& doc) {
  return count_all(doc.materials) - doc.materials.size();
}

std::vector<TextureRef> texture_references(const Document& doc) {
  std::vector<TextureRef> refs;
  collect_textures(doc.materials, "", true, refs);
  return refs;
}

} // namespace aam
