// bake — the lighting map (contract in bake.h; the parts in bake/).
//
// The steps: lights from the parameters; the scene (world positions,
// smoothing normals, albedo) and its Embree BVH; the UV layer (kept or
// generated, bake/uv_layer); the lightmaps (bake/lightmap); the pages
// encoded; the layer and the TS blocks written into the document
// (bake/apply). The document changes only once everything has succeeded.
#include "bake.h"

#include "bake/apply.h"
#include "bake/geometry.h"
#include "bake/lightmap.h"
#include "bake/lights.h"
#include "bake/uv_layer.h"
#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>
#include <aam/image/image.h>
#include <aam/raytrace.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace aam::filters {

namespace {

namespace names = core_filters::bake;

std::string parse_sky(const std::string& text, baker::Rgb* out) {
  if (text.empty()) return {};
  double c[3];
  std::string_view s = text;
  for (int k = 0; k < 3; ++k) {
    while (!s.empty() && s.front() == ' ')
      s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), c[k]);
    if (r.ec != std::errc() || !std::isfinite(c[k]) || c[k] < 0)
      return "sky '" + text + "': expected R,G,B, three numbers >= 0";
    s.remove_prefix(static_cast<size_t>(r.ptr - s.data()));
    while (!s.empty() && s.front() == ' ')
      s.remove_prefix(1);
    if (k < 2) {
      if (s.empty() || s.front() != ',') return "sky '" + text + "': expected R,G,B, three numbers >= 0";
      s.remove_prefix(1);
    }
  }
  if (!s.empty()) return "sky '" + text + "': expected R,G,B, three numbers >= 0";
  *out = {c[0], c[1], c[2]};
  return {};
}

/// The lights of the flags (not the lights file): "" or the problem.
std::string flag_lights(const BakeOptions& o, baker::Lights* lights) {
  if (std::string p = baker::parse_suns(o.sun, &lights->suns); !p.empty()) return p;
  if (std::string p = baker::parse_points(o.point, &lights->points); !p.empty()) return p;
  return parse_sky(o.sky, &lights->sky);
}

/// "" or the problem; the lights of the flags and the file go to `lights`.
std::string check_options(const BakeOptions& o, baker::Lights* lights) {
  if (std::string p = flag_lights(o, lights); !p.empty()) return p;
  // The lights file is part of the command line: a broken one fails every
  // asset alike, so it is found before any is read.
  if (!o.lights.empty())
    if (Status s = baker::read_lights_file(o.lights, lights); !s.ok()) return s.message;
  if (o.padding > o.resolution / 8)
    return "padding " + std::to_string(o.padding) + " is more than resolution / 8 (" +
           std::to_string(o.resolution / 8) + ")";
  return {};
}

std::string objects_json(const Document& doc, const baker::UvLayer& layer) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const baker::ObjectLayer& o = layer.objects[i];
    if (o.pages.empty()) continue;
    nlohmann::ordered_json j;
    j["name"] = doc.objects[i].name;
    j["uv"] = o.kept ? "kept" : "generated";
    nlohmann::ordered_json pages = nlohmann::ordered_json::array();
    for (uint32_t p : o.pages)
      pages.push_back(layer.layout.pages[p].file);
    j["pages"] = pages;
    j["charts"] = o.stats.charts;
    j["triangles"] = o.stats.triangles;
    if (!o.kept) {
      j["fill"] = o.stats.fill;
      j["density_spread"] = o.stats.density_spread;
      j["stretch"] = o.stats.stretch_l2;
      j["overlaps"] = o.stats.overlaps;
    }
    list.push_back(std::move(j));
  }
  return list.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

/// The page as an image (its memory moves: a 4096^2 page is 200 MB).
image::Image to_image(baker::PageImage&& page) {
  image::Image out;
  out.width = static_cast<int>(page.width);
  out.height = static_cast<int>(page.height);
  out.channels = 3;
  out.pixels = std::move(page.rgb);
  return out;
}

std::string hdr_name(const std::string& png) {
  return png.substr(0, png.size() - 4) + ".hdr";
}

} // namespace

Status bake(Document& doc, const BakeOptions& options, BakeReport* report, Progress* progress) {
  baker::Lights lights;
  if (std::string p = check_options(options, &lights); !p.empty()) return Status::invalid("bake: " + p);
  if (!(options.resolution >= 16 && options.resolution <= kBakeMaxResolution))
    return Status::invalid("bake: resolution must be in 16.." + std::to_string(kBakeMaxResolution));
  BakeReport r;
  if (lights.empty()) {
    lights.sky = {1, 1, 1};
    r.notes = "no light given: baked a white sky's occlusion (--sky 1,1,1)";
  }
  const std::string stem = options.output_name.empty() ? "lightmap" : options.output_name;

  if (progress) progress->phase("uv", 0.0, 0.1, doc.triangle_count(), "triangles");
  std::vector<std::string> notes;
  const baker::BakeScene scene = baker::build_scene(doc, options.input_dir, &notes);
  std::string error;
  std::unique_ptr<raytrace::Scene> rays = raytrace::Scene::build(scene.soup, &error);
  if (!rays) return Status::invalid("bake: the ray tracer could not build the scene: " + error);
  baker::UvLayer layer;
  if (Status s = baker::make_uv_layer(doc, scene, options, stem, &layer, nullptr); !s.ok()) return s;
  if (progress && !progress->update(0.1)) return Status::cancelled("bake: cancelled");

  baker::LightmapSettings settings;
  settings.lighting.lights = lights;
  settings.lighting.samples = options.samples;
  settings.lighting.hemisphere_rays = options.ao;
  settings.lighting.ao_distance = options.ao_distance;
  settings.bounces = options.bounces;
  settings.denoise = options.denoise;
  settings.exposure = options.exposure;
  baker::Lightmaps maps;
  if (Status s = baker::bake_lightmaps(scene, *rays, layer.layout, settings, &maps, progress, 0.1, 0.95);
      !s.ok())
    return s;

  if (progress) progress->phase("encode", 0.95, 1.0, maps.pages.size(), "pages");
  for (size_t p = 0; p < maps.pages.size(); ++p) {
    const image::Image picture = to_image(std::move(maps.pages[p]));
    r.files.push_back({layer.layout.pages[p].file, image::encode_png(picture, options.exposure, true)});
    if (options.hdr) r.files.push_back({hdr_name(layer.layout.pages[p].file), image::encode_hdr(picture)});
    if (progress && !progress->update(0.95 + 0.05 * (p + 1) / maps.pages.size()))
      return Status::cancelled("bake: cancelled");
  }

  const baker::ApplyStats applied = baker::apply_layer(&doc, scene, layer);

  r.pages = layer.layout.pages.size();
  r.charts = layer.layout.chart_count;
  size_t covered = 0, texels = 0;
  for (size_t p = 0; p < maps.pages.size(); ++p) {
    covered += maps.covered[p];
    texels += static_cast<size_t>(layer.layout.pages[p].width) * layer.layout.pages[p].height;
  }
  r.fill = texels ? static_cast<double>(covered) / texels : 0;
  r.density_spread = layer.atlas.density_spread;
  r.stretch = layer.atlas.stretch_l2;
  r.overlaps = layer.atlas.overlaps;
  for (const baker::ObjectLayer& o : layer.objects)
    if (!o.pages.empty()) ++(o.kept ? r.objects_kept : r.objects_generated);
  r.texels_baked = covered;
  r.texels_filled = maps.texels_filled;
  r.rays = maps.rays;
  r.seams = maps.seams;
  r.seam_error = maps.seam_error;
  r.seam_error_unstitched = maps.seam_error_unstitched;
  r.materials_cloned = applied.materials_cloned;
  r.materials_added = applied.materials_added;
  r.uv_streams_dropped = applied.uv_streams_dropped;
  r.objects_split = applied.objects_split;
  r.objects_json = objects_json(doc, layer);
  for (const std::string& n : notes)
    r.notes += (r.notes.empty() ? "" : "; ") + n;
  if (progress) progress->update(1.0);
  if (report) *report = std::move(r);
  return Status::success();
}

namespace {

std::string summary(const BakeOptions&, const BakeReport& r) {
  auto plural = [](size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  std::string s = plural(r.pages, "page", "pages") + ", " + plural(r.charts, "chart", "charts") + ", " +
                  plural(r.texels_baked, "texel", "texels") + " baked";
  if (r.texels_filled) s += " (" + std::to_string(r.texels_filled) + " inside geometry, filled)";
  s += ", " + std::to_string(r.rays) + " rays";
  if (r.objects_kept) s += ", " + plural(r.objects_kept, "object kept its UVs", "objects kept their UVs");
  if (!r.notes.empty()) s += "; " + r.notes;
  return s;
}

} // namespace

const Filter& bake_filter() {
  static const FilterBinding<BakeOptions, BakeReport> filter{
      {core_filters::kBake, "Lightmap bake", FilterCategory::Lighting,
       "Bakes the lighting map XVR draws (a material's TS: Y secondary texture, map channel 5, through UV "
       "layer 1) with Embree on every core: suns, point lights and a sky with its occlusion, and diffuse "
       "bounces. A texel holds irradiance, linear, not multiplied by the material colour: the sum over "
       "lights of E max(0, n.l) V, plus the sky times its cosine-weighted unoccluded fraction, plus the "
       "bounces. Keeps an object's layer-1 UVs when they are valid for baking, else generates them "
       "(charts along smoothing, material and angle borders, CGAL LSCM, one texel density, packed into "
       "pages). Writes the pages as PNG beside the document (<output>_lm<page>.png) and sets each "
       "material's TS block; materials shared by objects on different pages are cloned (<name> [lm "
       "<page>]). With no light given: a white sky (ambient occlusion)."},
      ParamTable<BakeOptions>()
          .choice(
              names::kUv, &BakeOptions::uv, "Lightmap UVs",
              "auto: keep an object's layer-1 UVs when they are valid for baking (every triangle has them, "
              "inside [0,1], no overlaps within one image), else generate; keep: fail unless they are; "
              "generate: always make new ones.",
              {{"auto", BakeUv::Auto}, {"keep", BakeUv::Keep}, {"generate", BakeUv::Generate}})
          .integer(names::kResolution, &BakeOptions::resolution, "Resolution",
                   "Page size in texels (square pages).", 16, kBakeMaxResolution)
          .number(
              names::kTexelSize, &BakeOptions::texel_size, "Texel size",
              "World units per texel of generated UVs; 0: the smallest at which every chart fits one page.",
              0.0, 1e30)
          .integer(names::kPadding, &BakeOptions::padding, "Padding",
                   "Texels between generated charts and from the page border (at most resolution / 8).", 2,
                   64)
          .number(names::kChartAngle, &BakeOptions::chart_angle, "Chart angle",
                  "Degrees: generated charts are cut where the surface turns more than this (and along "
                  "smoothing-group and material borders).",
                  1.0, 179.0)
          .text(names::kSun, &BakeOptions::sun, "Suns",
                "DX,DY,DZ:E[:R,G,B][:ANGLE]: direction towards the sun, irradiance on a surface facing it, "
                "colour, angular radius in degrees (soft shadows); several separated by ';'.")
          .text(names::kPoint, &BakeOptions::point, "Point lights",
                "X,Y,Z:I[:R,G,B][:RADIUS]: position, intensity (falling off as 1/d^2), colour, radius (soft "
                "shadows); several separated by ';'.")
          .text(names::kSky, &BakeOptions::sky, "Sky",
                "R,G,B: radiance of a uniform sky; a texel gets it times the cosine-weighted unoccluded "
                "fraction of its hemisphere.")
          .path(names::kLights, &BakeOptions::lights, "Lights file",
                "A JSON file of lights (schema aamopt-lights/1: suns, points, sky), added to the others.")
          .integer(names::kAo, &BakeOptions::ao, "Hemisphere rays",
                   "Rays per texel for the sky's occlusion, the test for texels inside geometry and each "
                   "bounce; 0: the sky is unoccluded.",
                   0, 4096)
          .number(names::kAoDistance, &BakeOptions::ao_distance, "Occlusion distance",
                  "Occluders farther than this (world units) do not shadow the sky; 0: any distance.", 0.0,
                  1e30)
          .integer(names::kBounces, &BakeOptions::bounces, "Bounces",
                   "Diffuse interreflections, with the material's Di (times its Tx image's mean) as albedo.",
                   0, 8)
          .integer(names::kSamples, &BakeOptions::samples, "Sub-samples",
                   "N: N x N stratified, jittered sub-samples per texel.", 1, 8)
          .flag(names::kDenoise, &BakeOptions::denoise, "Denoise",
                "An edge-aware denoiser (guided by position and normal, within a chart) over the noisy part: "
                "sky, soft shadows, bounces.")
          .number(names::kExposure, &BakeOptions::exposure, "Exposure",
                  "Texel values are multiplied by this before 8-bit sRGB encoding.", 1e-6, 1e6)
          .flag(names::kHdr, &BakeOptions::hdr, "HDR pages",
                "Also write each page as Radiance .hdr (linear values).")
          .text(kOutputNameParam, &BakeOptions::output_name, "Output name",
                "The stem the pages are named after; set by the host to the output's stem (empty: "
                "\"lightmap\").")
          .path(
              kInputDirectoryParam, &BakeOptions::input_dir, "Input directory",
              "Where the materials' Tx images are looked up for the bounces' albedo; set by the host to the "
              "input's directory (empty: not read).")
          .rule([](const BakeOptions& o) {
            baker::Lights lights;
            return check_options(o, &lights);
          }),
      OutputTable<BakeReport>()
          .count("pages", &BakeReport::pages, "Lightmap pages written.")
          .count("charts", &BakeReport::charts, "Charts over all pages.")
          .number("fill", &BakeReport::fill, "Covered texels / texels of all pages.")
          .number("density_spread", &BakeReport::density_spread,
                  "Max / min texel density over the generated charts (1: all equal).")
          .number("stretch", &BakeReport::stretch, "L2 stretch of the generated UVs (1: no distortion).")
          .count("overlaps", &BakeReport::overlaps, "Overlapping UV triangle pairs in generated layers.")
          .count("objects_kept", &BakeReport::objects_kept, "Objects whose layer-1 UVs were kept.")
          .count("objects_generated", &BakeReport::objects_generated, "Objects given generated UVs.")
          .count("texels_baked", &BakeReport::texels_baked, "Texels a triangle touches.")
          .count("texels_filled", &BakeReport::texels_filled,
                 "Texels found inside geometry (rays mostly hit back faces), filled from their chart.")
          .count("rays", &BakeReport::rays, "Rays traced.")
          .count("seams", &BakeReport::seams, "Seam edges (one smooth edge cut into two places) stitched.")
          .number("seam_error", &BakeReport::seam_error,
                  "Largest difference across a seam after stitching, in 8-bit steps.")
          .number("seam_error_unstitched", &BakeReport::seam_error_unstitched, "The same before stitching.")
          .count("materials_cloned", &BakeReport::materials_cloned,
                 "Materials copied because objects sharing one landed on different pages.")
          .count("materials_added", &BakeReport::materials_added,
                 "White lightmap materials added for objects without a material.")
          .count(
              "objects_split", &BakeReport::objects_split,
              "Objects whose charts landed on several pages: their groups were split by page and they got a "
              "new multi-material (one sub-material per material and page).")
          .count("uv_streams_dropped", &BakeReport::uv_streams_dropped,
                 "Layer-0 UV streams of groups whose material draws no Tx (XVR never used them).")
          .text("objects", &BakeReport::objects_json,
                "Per object, as a JSON array: name, uv (kept or generated), pages, charts, triangles, and "
                "for generated UVs fill, density_spread, stretch, overlaps.")
          .text("notes", &BakeReport::notes, "Lights defaulted, textures that could not be read."),
      bake,
      summary};
  return filter;
}

} // namespace aam::filters
