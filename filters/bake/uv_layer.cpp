// The lightmap UV layer of a bake (see uv_layer.h).
#include "uv_layer.h"

#include "common/union_find.h"

#include <aam/queries.h>

#include <algorithm>
#include <cmath>

namespace aam::filters::baker {

namespace {

/// The key of a group's material for kept-UV images (see uv_layer.h).
std::string material_key(const Document& doc, const Object& o, const Group& g) {
  const Material* top = find_material(doc, o.material_id);
  if (!top) return "none";
  const std::string id = "m" + std::to_string(top->id);
  if (!top->is_multi() || top->sub_materials->empty()) return id;
  if (g.id < 0) return "none";
  return id + "s" + std::to_string(static_cast<size_t>(g.id) % top->sub_materials->size());
}

bool has_layer1(const Document& doc, const Object& o, std::string* missing) {
  for (size_t g = 0; g < o.groups.size(); ++g)
    if (!o.groups[g].triangles.empty() && layer_stream(doc, o, o.groups[g], 1) < 0) {
      *missing = "object \"" + o.name + "\": group " + std::to_string(g) + " has no layer-1 UVs";
      return false;
    }
  return true;
}

bool shares_material(const Document& doc, const Object& a, const Object& b) {
  for (const Group& ga : a.groups)
    for (const Group& gb : b.groups)
      if (group_material(doc, a, ga) == group_material(doc, b, gb)) return true;
  return false;
}

double world_area2(const BakeScene& scene, uint32_t t) {
  const float* p = scene.soup.positions.data();
  const uint32_t* i = scene.soup.indices.data() + 3 * t;
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = double(p[3 * i[1] + k]) - p[3 * i[0] + k];
    e2[k] = double(p[3 * i[2] + k]) - p[3 * i[0] + k];
  }
  const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
  return c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
}

} // namespace

Status make_uv_layer(const Document& doc, const BakeScene& scene, const BakeOptions& options,
                     const std::string& stem, UvLayer* out, Progress* progress) {
  UvLayer layer;
  layer.objects.resize(doc.objects.size());

  // Which objects keep their UVs.
  std::vector<uint32_t> kept;
  if (options.uv != BakeUv::Generate) {
    for (uint32_t oi = 0; oi < doc.objects.size(); ++oi) {
      const Object& o = doc.objects[oi];
      if (o.triangle_count() == 0) continue;
      std::string missing;
      if (!has_layer1(doc, o, &missing)) {
        if (options.uv == BakeUv::Keep) return Status::invalid("bake: uv keep: " + missing);
        continue;
      }
      std::vector<uint32_t> with = {oi};
      for (uint32_t k : kept)
        if (shares_material(doc, doc.objects[k], o)) with.push_back(k);
      std::sort(with.begin(), with.end());
      const LayerCheck check = check_layer1(doc, with);
      if (!check.valid) {
        if (options.uv == BakeUv::Keep)
          return Status::invalid("bake: uv keep: the layer-1 UVs are not valid for baking: " + check.problem);
        continue;
      }
      kept.push_back(oi);
      layer.objects[oi].kept = true;
    }
  }

  // Generated UVs for the others: an atlas of a document holding only them.
  Document rest;
  rest.materials = doc.materials;
  rest.smoothing_groups_enabled = doc.smoothing_groups_enabled;
  std::vector<uint32_t> rest_of; // rest object -> doc object
  for (uint32_t oi = 0; oi < doc.objects.size(); ++oi)
    if (!layer.objects[oi].kept && doc.objects[oi].triangle_count() > 0) {
      Object copy;
      const Object& o = doc.objects[oi];
      copy.id = o.id;
      copy.name = o.name;
      copy.material_id = o.material_id;
      copy.transform = o.transform;
      copy.positions = o.positions;
      for (const Group& g : o.groups) {
        Group c;
        c.id = g.id;
        c.triangles = g.triangles;
        copy.groups.push_back(std::move(c));
      }
      rest.objects.push_back(std::move(copy));
      rest_of.push_back(oi);
    }
  Atlas atlas;
  if (!rest.objects.empty()) {
    AtlasOptions ao;
    ao.resolution = options.resolution;
    ao.texel_size = options.texel_size;
    ao.padding = options.padding;
    ao.chart_angle = options.chart_angle;
    if (Status s = make_atlas(rest, ao, &atlas, progress); !s.ok()) {
      s.message = "bake: " + s.message;
      return s;
    }
  }
  layer.generated_pages = static_cast<uint32_t>(atlas.pages);
  layer.atlas = atlas.stats;
  Layout& layout = layer.layout;
  for (uint32_t p = 0; p < atlas.pages; ++p)
    layout.pages.push_back({stem + "_lm" + std::to_string(p) + ".png",
                            static_cast<uint32_t>(options.resolution),
                            static_cast<uint32_t>(options.resolution)});

  const size_t triangles = scene.triangles.size();
  layout.page.assign(triangles, -1);
  layout.chart.assign(triangles, 0);
  layout.uv.assign(6 * triangles, 0.0f);
  layout.baked.assign(triangles, 0);
  layout.chart_count = static_cast<uint32_t>(atlas.charts.size());

  // Generated: atlas triangles are in the rest document's order, which is
  // the scene's order restricted to those objects.
  {
    size_t at = 0;
    for (size_t r = 0; r < rest.objects.size(); ++r) {
      const uint32_t oi = rest_of[r];
      ObjectLayer& ol = layer.objects[oi];
      ol.stats = atlas.object_stats[r];
      for (uint32_t t = scene.object_first[oi]; t < scene.object_first[oi + 1]; ++t, ++at) {
        layout.page[t] = static_cast<int32_t>(atlas.triangle_page[at]);
        layout.chart[t] = atlas.triangle_chart[at];
        for (int k = 0; k < 3; ++k) {
          layout.uv[6 * t + 2 * k] = atlas.triangle_uv[at][k].x;
          layout.uv[6 * t + 2 * k + 1] = atlas.triangle_uv[at][k].y;
        }
        if (std::find(ol.pages.begin(), ol.pages.end(), atlas.triangle_page[at]) == ol.pages.end())
          ol.pages.push_back(atlas.triangle_page[at]);
      }
    }
  }

  // Kept: one image per material, charts as the UVs connect.
  for (uint32_t oi : kept) {
    const Object& o = doc.objects[oi];
    ObjectLayer& ol = layer.objects[oi];
    UnionFind charts(o.tex_coords.size());
    uint32_t t = scene.object_first[oi];
    std::vector<std::pair<uint32_t, uint32_t>> first_tv; // scene triangle, its first TV index
    for (const Group& g : o.groups) {
      const int stream = layer_stream(doc, o, g, 1);
      const std::string key = material_key(doc, o, g);
      uint32_t page = 0;
      for (page = 0; page < layer.kept_images.size(); ++page)
        if (layer.kept_images[page].key == key) break;
      if (page == layer.kept_images.size()) {
        layer.kept_images.push_back({key, group_material(doc, o, g)});
        layout.pages.push_back({stem + "_lm_" + key + ".png", static_cast<uint32_t>(options.resolution),
                                static_cast<uint32_t>(options.resolution)});
      }
      page += layer.generated_pages;
      if (std::find(ol.pages.begin(), ol.pages.end(), page) == ol.pages.end()) ol.pages.push_back(page);
      for (size_t i = 0; i < g.triangles.size(); ++i, ++t) {
        const TexTriangle& ti = g.tex[static_cast<size_t>(stream)][i];
        layout.page[t] = static_cast<int32_t>(page);
        for (int k = 0; k < 3; ++k) {
          const Vec2 uv = o.tex_coords[ti[k]];
          layout.uv[6 * t + 2 * k] = uv.x;
          layout.uv[6 * t + 2 * k + 1] = uv.y;
        }
        charts.unite(ti[0], ti[1]);
        charts.unite(ti[0], ti[2]);
        first_tv.push_back({t, ti[0]});
      }
    }
    // Chart ids: global, numbered in order of first appearance.
    std::vector<uint32_t> id(o.tex_coords.size(), UINT32_MAX);
    size_t object_charts = 0;
    for (const auto& [tri, tv] : first_tv) {
      const uint32_t root = charts.find(tv);
      if (id[root] == UINT32_MAX) {
        id[root] = layout.chart_count++;
        ++object_charts;
      }
      layout.chart[tri] = id[root];
    }
    ol.stats.triangles = first_tv.size();
    ol.stats.charts = object_charts;
    ol.stats.pages = ol.pages.size();
  }

  for (size_t t = 0; t < triangles; ++t)
    layout.baked[t] = layout.page[t] >= 0 && world_area2(scene, static_cast<uint32_t>(t)) > 0;
  *out = std::move(layer);
  return Status::success();
}

} // namespace aam::filters::baker
