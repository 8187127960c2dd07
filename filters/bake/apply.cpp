// Wiring a bake into the document (see apply.h).
#include "apply.h"

#include <aam/queries.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

namespace aam::filters::baker {

namespace {

/// The lighting map block: what XVR reads for a baked secondary map.
void set_lightmap(Material* m, const std::string& file) {
  m->secondary.flag = Flag::Yes;
  Texture& t = m->secondary.texture;
  t.file = file;
  t.channel = 5;
  t.intensity = 1.0f;
  t.u_tiling = t.v_tiling = 1.0f;
  t.u_offset = t.v_offset = 0.0f;
}

Material* find_mutable(Document* doc, int32_t id) {
  for (Material& m : doc->materials)
    if (m.id == id) return &m;
  return nullptr;
}

int32_t next_material_id(const Document& doc) {
  int32_t id = static_cast<int32_t>(doc.materials.size());
  for (const Material& m : doc.materials)
    id = std::max(id, m.id + 1);
  return id;
}

/// The (sub-)material a group of an object with top-level material `top`
/// uses, as group_material decides.
Material* group_material_of(Material* top, const Group& g) {
  if (!top || !top->is_multi() || top->sub_materials->empty()) return top;
  if (g.id < 0) return nullptr;
  return &(*top->sub_materials)[static_cast<size_t>(g.id) % top->sub_materials->size()];
}

std::string page_label(const UvLayer& layer, uint32_t page) {
  return page < layer.generated_pages ? std::to_string(page) : "kept";
}

/// Which page each (sub-)material of the object's groups draws: "0" for a
/// plain material on page 0, "kept" for kept UVs, "s0=1 s2=0" for the
/// sub-materials of a multi-material whose groups landed on pages 1 and 0.
/// Objects with one MatID and one target share the material; others get a
/// copy.
std::string target_of(const Document& doc, const Object& o, const UvLayer& layer, uint32_t first) {
  const Material* top = find_material(doc, o.material_id);
  const bool multi = top && top->is_multi() && !top->sub_materials->empty();
  std::map<std::string, std::string> pages;
  uint32_t t = first;
  for (const Group& g : o.groups) {
    if (!g.triangles.empty()) {
      const std::string key =
          multi ? (g.id < 0 ? "none" : "s" + std::to_string(size_t(g.id) % top->sub_materials->size())) : "";
      pages.emplace(key, page_label(layer, static_cast<uint32_t>(layer.layout.page[t])));
    }
    t += static_cast<uint32_t>(g.triangles.size());
  }
  std::string out;
  for (const auto& [key, page] : pages)
    out += (out.empty() ? "" : " ") + (key.empty() ? page : key + "=" + page);
  return out;
}

/// Whether every group of the object lies on one page and groups of one
/// (sub-)material on the same one: then each material the object uses
/// names one page. Kept UVs always do (one image per material).
bool on_one_page_per_material(const Document& doc, const Object& o, const UvLayer& layer, uint32_t first) {
  std::map<const Material*, int32_t> page_of;
  uint32_t t = first;
  for (const Group& g : o.groups) {
    const Material* m = group_material(doc, o, g);
    for (size_t i = 0; i < g.triangles.size(); ++i, ++t) {
      const auto [it, inserted] = page_of.emplace(m, layer.layout.page[t]);
      if (!inserted && it->second != layer.layout.page[t]) return false;
    }
  }
  return true;
}

Material white_material(const std::string& name) {
  Material white;
  white.name = name;
  white.class_name = "Standard";
  white.ambient = white.diffuse = Color{1, 1, 1};
  white.specular = Color{0, 0, 0};
  white.transparency = 0.0f;
  white.shininess = 0.0f;
  white.primary.flag = Flag::No;
  return white;
}

/// An object whose charts landed on several pages while one of its
/// materials can name only one: its groups are split by page, and it gets a
/// new multi-material whose sub-materials are copies of what each part used
/// (white without a material), one per (material, page), each naming its
/// page. The triangles, their streams and normals move with them, in order.
void split_by_page(Document* doc, size_t oi, const BakeScene& scene, const UvLayer& layer) {
  Object& o = doc->objects[oi];
  const Layout& layout = layer.layout;
  struct Part {
    const Material* source;
    int32_t page;
  };
  std::vector<Part> parts;
  std::vector<Group> groups;
  uint32_t t = scene.object_first[oi];
  for (const Group& g : o.groups) {
    const Material* source = group_material(*doc, o, g);
    std::map<int32_t, size_t> group_of_page; // page -> index into groups
    for (size_t i = 0; i < g.triangles.size(); ++i, ++t) {
      const int32_t page = layout.page[t];
      auto it = group_of_page.find(page);
      if (it == group_of_page.end()) {
        size_t part = 0;
        while (part < parts.size() && !(parts[part].source == source && parts[part].page == page))
          ++part;
        if (part == parts.size()) parts.push_back({source, page});
        Group split;
        split.id = static_cast<int32_t>(part);
        groups.push_back(std::move(split));
        it = group_of_page.emplace(page, groups.size() - 1).first;
      }
      Group& to = groups[it->second];
      to.triangles.push_back(g.triangles[i]);
      for (int k = 0; k < 2; ++k)
        if (!g.tex[k].empty()) to.tex[k].push_back(g.tex[k][i]);
      if (!g.normal_indices.empty()) to.normal_indices.push_back(g.normal_indices[i]);
    }
  }
  Material multi;
  multi.id = next_material_id(*doc);
  const Material* top = find_material(*doc, o.material_id);
  multi.name = (top && top->name ? *top->name : std::string("aamopt lightmap")) + " [lm split]";
  multi.class_name = "Multi";
  multi.sub_materials.emplace();
  for (size_t k = 0; k < parts.size(); ++k) {
    const std::string page = std::to_string(parts[k].page);
    Material sub = parts[k].source ? *parts[k].source : white_material("aamopt lightmap");
    sub.id = static_cast<int32_t>(k);
    sub.name = sub.name.value_or("Material") + " [lm " + page + "]";
    set_lightmap(&sub, layout.pages[static_cast<size_t>(parts[k].page)].file);
    multi.sub_materials->push_back(std::move(sub));
  }
  o.material_id = multi.id;
  o.groups = std::move(groups);
  doc->materials.push_back(std::move(multi));
}

} // namespace

ApplyStats apply_layer(Document* doc, const BakeScene& scene, const UvLayer& layer) {
  ApplyStats stats;
  const Layout& layout = layer.layout;

  // Before any material changes: each group's layer-0 stream.
  std::vector<std::vector<int>> layer0(doc->objects.size());
  for (size_t oi = 0; oi < doc->objects.size(); ++oi)
    for (const Group& g : doc->objects[oi].groups)
      layer0[oi].push_back(layer_stream(*doc, doc->objects[oi], g, 0));

  // Which material each object ends with: a material keeps its id for the
  // first target (page, or "kept") that claims it and is cloned for others.
  std::map<std::pair<int32_t, std::string>, int32_t> claims; // (original id, target) -> id used
  std::map<int32_t, bool> claimed;
  for (size_t oi = 0; oi < doc->objects.size(); ++oi) {
    Object& o = doc->objects[oi];
    const ObjectLayer& ol = layer.objects[oi];
    if (o.triangle_count() == 0 || ol.pages.empty()) continue;
    if (!on_one_page_per_material(*doc, o, layer, scene.object_first[oi])) continue; // split below
    const std::string target = target_of(*doc, o, layer, scene.object_first[oi]);
    const bool has_material = find_material(*doc, o.material_id) != nullptr;
    const int32_t original = has_material ? o.material_id : -1;
    const auto claim = claims.find({original, target});
    if (claim != claims.end()) {
      o.material_id = claim->second;
    } else if (!has_material) {
      Material white = white_material("aamopt lightmap [lm " + target + "]");
      white.id = next_material_id(*doc);
      doc->materials.push_back(white);
      ++stats.materials_added;
      claims[{original, target}] = white.id;
      o.material_id = white.id;
    } else if (!claimed[original]) {
      claimed[original] = true;
      claims[{original, target}] = original;
    } else {
      Material copy = *find_material(*doc, original);
      copy.id = next_material_id(*doc);
      copy.name = copy.name.value_or("Material") + " [lm " + target + "]";
      doc->materials.push_back(copy);
      ++stats.materials_cloned;
      claims[{original, target}] = copy.id;
      o.material_id = copy.id;
    }

    // The TS block of every (sub-)material the object's groups use.
    Material* top = find_mutable(doc, o.material_id);
    uint32_t t = scene.object_first[oi];
    for (const Group& g : o.groups) {
      Material* m = group_material_of(top, g);
      if (m && !g.triangles.empty()) set_lightmap(m, layout.pages[static_cast<size_t>(layout.page[t])].file);
      t += static_cast<uint32_t>(g.triangles.size());
    }
  }

  // Generated UVs: texture vertices and streams.
  for (size_t oi = 0; oi < doc->objects.size(); ++oi) {
    Object& o = doc->objects[oi];
    if (layer.objects[oi].kept || o.triangle_count() == 0) continue;
    std::unordered_map<uint64_t, uint32_t> index_of;
    std::vector<Vec2> added;
    const uint32_t base = static_cast<uint32_t>(o.tex_coords.size());
    uint32_t t = scene.object_first[oi];
    const Material* top = find_material(*doc, o.material_id);
    for (size_t gi = 0; gi < o.groups.size(); ++gi) {
      Group& g = o.groups[gi];
      std::vector<TexTriangle> lightmap(g.triangles.size());
      for (size_t i = 0; i < g.triangles.size(); ++i, ++t)
        for (int k = 0; k < 3; ++k) {
          const float u = layout.uv[6 * t + 2 * k], v = layout.uv[6 * t + 2 * k + 1];
          uint32_t bu, bv;
          std::memcpy(&bu, &u, 4);
          std::memcpy(&bv, &v, 4);
          const uint64_t key = (uint64_t{bu} << 32) | bv;
          auto [it, inserted] = index_of.emplace(key, base + static_cast<uint32_t>(added.size()));
          if (inserted) added.push_back({u, v});
          lightmap[i][k] = it->second;
        }
      const Material* m =
          top && top->is_multi() && !top->sub_materials->empty()
              ? (g.id < 0 ? nullptr
                          : &(*top->sub_materials)[static_cast<size_t>(g.id) % top->sub_materials->size()])
              : top;
      const bool draws_tx = m && m->primary.flag == Flag::Yes;
      const int old0 = layer0[oi][gi];
      if (draws_tx) {
        // Layer 0 as it was; a group that had none (a file inconsistent
        // with its Tx: Y) gets the lightmap UVs there too.
        std::vector<TexTriangle> first = old0 >= 0 ? g.tex[static_cast<size_t>(old0)] : lightmap;
        g.tex[0] = std::move(first);
        g.tex[1] = std::move(lightmap);
      } else {
        if (old0 >= 0) ++stats.uv_streams_dropped;
        g.tex[0] = std::move(lightmap);
        g.tex[1].clear();
      }
    }
    o.tex_coords.insert(o.tex_coords.end(), added.begin(), added.end());
  }

  // Objects on several pages, now that their streams are in place.
  for (size_t oi = 0; oi < doc->objects.size(); ++oi) {
    const Object& o = doc->objects[oi];
    if (layer.objects[oi].kept || o.triangle_count() == 0) continue;
    if (on_one_page_per_material(*doc, o, layer, scene.object_first[oi])) continue;
    split_by_page(doc, oi, scene, layer);
    ++stats.objects_split;
    ++stats.materials_added;
  }
  return stats;
}

} // namespace aam::filters::baker
