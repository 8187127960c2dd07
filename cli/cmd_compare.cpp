// `aamopt compare A B [--json] [--samples N]`: how far apart two meshes are
// (Hausdorff, mean and RMS surface distance, both ways, absolute and as
// fractions of A's bounding-box diagonal) and how their UV stretch differs
// per layer. The measuring is aam_measure's (measure/); this file reads,
// prints and maps outcomes to exit codes.
#include "command.h"
#include "exit_codes.h"
#include "input.h"
#include "measure_json.h"
#include "messages.h"
#include "text.h"

#include <aam/host/json_values.h>
#include <aam/mesh_files.h>

#include "surface_distance.h"
#include "uv_stretch.h"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

namespace aam::cli {

namespace {

struct CompareOptions {
  std::string a, b;
  bool json = false;
  size_t samples = measure::kDefaultSamples;
  double hausdorff_error = measure::kDefaultHausdorffError;
  bool lenient = false;
};

/// A document read from any format aamopt reads, by its content (load_input).
struct Input {
  std::optional<Document> doc;
  Format format = Format::Aam;
  int exit_code = kExitOk;
};

Input read_input(const std::string& path, bool lenient) {
  Input in;
  LoadedAam loaded = load_input(path, InputOptions{false, lenient});
  print_diagnostics(stderr, loaded.diagnostics);
  in.format = loaded.format;
  in.doc = std::move(loaded.document);
  in.exit_code = loaded.exit_code;
  return in;
}

nlohmann::ordered_json side_json(const std::string& path, const Input& in, const measure::SurfaceStats& s) {
  nlohmann::ordered_json j;
  j["file"] = path;
  j["format"] = format_key(in.format);
  j["object_count"] = in.doc->objects.size();
  j["vertex_count"] = in.doc->vertex_count();
  j["triangle_count"] = s.triangle_count;
  j["degenerate_triangle_count"] = s.degenerate_count;
  j["area"] = s.area;
  if (s.triangle_count == 0) {
    j["bounding_box"] = nullptr;
  } else {
    auto vec = [](const Vec3& v) {
      return nlohmann::ordered_json::array(
          {host::json_float(v.x), host::json_float(v.y), host::json_float(v.z)});
    };
    j["bounding_box"] = {{"min", vec(s.box_min)}, {"max", vec(s.box_max)}};
  }
  j["diagonal"] = s.diagonal;
  return j;
}

/// `diagonal` is printed when > 0 (side A: the unit of the fractions).
void print_side(const char* label, const std::string& path, const Input& in, const measure::SurfaceStats& s,
                double diagonal) {
  std::string degenerate =
      s.degenerate_count ? fmt::format(" ({} without area, left out)", s.degenerate_count) : "";
  fmt::print("{}: {} ({}): {}, {}, {}{}, area {:.6g}{}\n", label, path, format_name(in.format),
             plural(in.doc->objects.size(), "object", "objects"),
             plural(in.doc->vertex_count(), "vertex", "vertices"),
             plural(s.triangle_count, "triangle", "triangles"), degenerate, s.area,
             diagonal > 0 ? fmt::format(", bounding-box diagonal {:.6g}", diagonal) : "");
}

void print_human(const CompareOptions& o, const Input& a, const Input& b, const measure::SurfaceDistance& d,
                 const std::array<measure::UvStretch, 2>& sa, const std::array<measure::UvStretch, 2>& sb) {
  print_side("A", o.a, a, d.a, d.diagonal);
  print_side("B", o.b, b, d.b, 0);
  const measure::Distances f = d.fraction(d.symmetric);
  fmt::print("{:<12}{:<14}{:<18}{:<14}{}\n", "distance", "symmetric", "of A's diagonal", "A -> B", "B -> A");
  auto row = [&](const char* name, double sym, double frac, double ab, double ba) {
    fmt::print("{:<12}{:<14.6g}{:<18.6g}{:<14.6g}{:.6g}\n", name, sym, frac, ab, ba);
  };
  row("hausdorff", d.symmetric.hausdorff, f.hausdorff, d.a_to_b.hausdorff, d.b_to_a.hausdorff);
  row("mean", d.symmetric.mean, f.mean, d.a_to_b.mean, d.b_to_a.mean);
  row("rms", d.symmetric.rms, f.rms, d.a_to_b.rms, d.b_to_a.rms);
  fmt::print("uv stretch (L2 normalized per group / over the layer; 1 = no distortion)\n");
  for (int layer = 0; layer < 2; ++layer) {
    const measure::UvStretch &x = sa[layer], &y = sb[layer];
    auto value = [](const measure::UvStretch& s) {
      if (!s.present()) return std::string("none");
      std::string v = s.l2_normalized > 0
                          ? fmt::format("{:.6g} / {:.6g}", s.l2_group_normalized, s.l2_normalized)
                          : std::string("-");
      if (s.degenerate_uv_count) v += fmt::format(" ({} without UV area)", s.degenerate_uv_count);
      return v;
    };
    std::string change;
    if (x.l2_normalized > 0 && y.l2_normalized > 0)
      change = fmt::format("; change {:+.3g} / {:+.3g}", y.l2_group_normalized - x.l2_group_normalized,
                           y.l2_normalized - x.l2_normalized);
    if (!x.present() && !y.present())
      fmt::print("  layer {}    none\n", layer);
    else
      fmt::print("  layer {}    A {}, B {}{}\n", layer, value(x), value(y), change);
  }
  fmt::print("sampling: {} quadrature points on A, {} on B (--samples {}); Hausdorff within {:.3g}\n",
             d.a_to_b.sample_count, d.b_to_a.sample_count, o.samples, d.hausdorff_error_bound);
}

int run_compare(const CompareOptions& o) {
  Input a = read_input(o.a, o.lenient);
  if (!a.doc) return a.exit_code;
  Input b = read_input(o.b, o.lenient);
  if (!b.doc) return b.exit_code;

  measure::DistanceOptions options;
  options.samples = o.samples;
  options.hausdorff_error = o.hausdorff_error;
  options.diagonal = document_diagonal(*a.doc);
  measure::DistanceResult r = measure::surface_distance(measure::soup_from_document(*a.doc),
                                                        measure::soup_from_document(*b.doc), options);
  if (!r.status.ok()) {
    // note: documents from the readers have indices in range and finite
    // positions, so what can fail is a surface without area.
    const bool a_empty = r.distance.a.area == 0;
    print_error(
        a_empty ? o.a : o.b,
        fmt::format("no triangle with an area: no distance to {} can be measured", a_empty ? o.b : o.a));
    return kExitInvalidInput;
  }
  const measure::SurfaceDistance& d = r.distance;
  const std::array<measure::UvStretch, 2> sa = measure::uv_stretch(*a.doc), sb = measure::uv_stretch(*b.doc);

  if (o.json) {
    nlohmann::ordered_json j;
    j["schema"] = kCompareSchema;
    j["a"] = side_json(o.a, a, d.a);
    j["b"] = side_json(o.b, b, d.b);
    j["diagonal"] = d.diagonal;
    j["samples"] = o.samples;
    j["hausdorff_error_bound"] = d.hausdorff_error_bound;
    j["distance"] = distance_json(d);
    j["fraction"] = fraction_json(d);
    j["uv_stretch"] = uv_stretch_json(sa, sb);
    fmt::print("{}\n", host::json_text(j));
    return kExitOk;
  }
  print_human(o, a, b, d, sa, sb);
  return kExitOk;
}

} // namespace

Command register_compare(CLI::App& parent) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* app = parent.add_subcommand(
      "compare", "Measure how far two meshes are apart (Hausdorff, mean, RMS) and their UV stretch.");
  app->add_option("A", options->a, "The reference mesh (AAM, OBJ, PLY, OFF, STL or glTF)")->required();
  app->add_option("B", options->b, "The mesh to measure against it, e.g. a simplification")->required();
  app->add_flag("--json", options->json, "Print JSON instead (shape: docs/cli.md, key \"schema\")");
  app->add_flag("--lenient", options->lenient,
                "OBJ, PLY, OFF input: drop invalid faces (counted in a warning) instead of failing");
  app->add_option("--samples", options->samples,
                  "Quadrature points per surface for the mean and RMS (at least one per triangle)")
      ->check(CLI::Range(size_t(1), size_t(100000000)))
      ->default_val(measure::kDefaultSamples);
  app->add_option("--hausdorff-error", options->hausdorff_error,
                  "Largest error of the Hausdorff distances, as a fraction of A's diagonal")
      ->check(finite_number())
      ->check(CLI::Range(1e-9, 1.0))
      ->default_val(measure::kDefaultHausdorffError);
  app->footer("Reads A and B (the format from the extension; any other extension is read as AAM),\n"
              "each as one triangle soup: frame 0 of every object, positions as stored. Prints the\n"
              "triangle counts, the distances from A to B, from B to A and the larger of the two\n"
              "(symmetric), absolute and as fractions of A's bounding-box diagonal, and per UV layer\n"
              "the L2 texture stretch of both (Sander et al. 2001, normalized so that 1 means no\n"
              "distortion) and its change. Hausdorff: CGAL's bounded-error algorithm, within\n"
              "--hausdorff-error of the true value. Mean and RMS: area-weighted, a midpoint rule on\n"
              "about --samples points per surface. Triangles without area are left out. No\n"
              "randomness: equal inputs give equal numbers. Exit 1 when a file is invalid or has no\n"
              "triangle with an area (and the other has), 2 for a bad command line, 3 when a file\n"
              "cannot be read.\n\n"
              "Examples:\n"
              "  aamopt compare scene.aam scene_lod1.aam\n"
              "  aamopt compare scan.ply scan-simplified.aam --json --samples 1000000");
  return {app, [options] { return run_compare(*options); }};
}

} // namespace aam::cli
