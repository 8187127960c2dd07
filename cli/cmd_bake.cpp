// `aamopt bake IN -o OUT.aam [lights] [sampling]`: the lighting map, as the
// `bake` filter makes it, run through the host like every filter; the pages
// are written beside OUT together with it.
#include "command.h"
#include "exit_codes.h"
#include "plugins.h"
#include "session.h"

#include <aam/core_filter_names.h>
#include <aam/host/pipeline.h>

#include <fmt/format.h>

#include <cmath>
#include <memory>

namespace aam::cli {

namespace {

namespace names = core_filters::bake;
using Json = nlohmann::ordered_json;

struct BakeFlags {
  std::string in;
  OutputFlags output;
  // Each as its text, set on the filter only when given (the filter's
  // defaults are the defaults: declared once, in its binding).
  std::string uv, resolution, texel_size, padding, chart_angle, sky, ao, ao_distance, bounces, samples,
      exposure, lights;
  std::vector<std::string> suns, points;
  bool no_denoise = false, hdr = false;
};

/// The schema of bake's own report.
constexpr const char* kBakeReportSchema = "aamopt-bake/1";

/// aamopt-bake/1 from the generic report: the input, the output and its
/// pages, the bake step's parameters and outputs (its per-object list as
/// JSON), and the time of each phase with the tracing rate.
Json bake_report(Json generic, const std::vector<PhaseTime>& phases) {
  Json r;
  r["schema"] = kBakeReportSchema;
  r["input"] = generic["input"];
  r["output"] = generic["output"];
  Json step = Json::object();
  for (const Json& s : generic["steps"])
    if (s["filter"] == core_filters::kBake) step = s;
  r["params"] = step.value("params", Json::object());
  Json outputs = step.value("outputs", Json::object());
  if (outputs.contains("objects") && outputs["objects"].is_string())
    outputs["objects"] = Json::parse(outputs["objects"].get<std::string>(), nullptr, false);
  r["bake"] = std::move(outputs);
  // Times to the microsecond and rates to the unit: more digits would only
  // be noise (and make the report harder to read).
  auto seconds = [](double s) { return std::round(s * 1e6) / 1e6; };
  auto rate = [](double units, double s) { return s > 0 ? std::round(units / s) : 0.0; };
  Json timing = Json::array();
  double total = 0, tracing = 0;
  for (const PhaseTime& p : phases) {
    if (p.step != core_filters::kBake) continue;
    Json t{{"phase", p.phase.empty() ? "setup" : p.phase}, {"seconds", seconds(p.seconds)}};
    if (p.units) {
      t["units"] = p.units;
      t["unit"] = p.unit;
      t["per_second"] = rate(double(p.units), p.seconds);
    }
    total += p.seconds;
    if (p.phase == "trace" || p.phase.rfind("bounce", 0) == 0) tracing += p.seconds;
    timing.push_back(std::move(t));
  }
  const double rays = r["bake"].value("rays", 0.0);
  r["timing"] = Json{{"note", "times vary from run to run; everything else in this report is deterministic"},
                     {"seconds", seconds(total)},
                     {"rays_per_second", rate(rays, tracing)},
                     {"phases", std::move(timing)}};
  return r;
}

int run_bake(const BakeFlags& f) {
  const char* cmd = "bake";
  const LoadedFilters& loaded = loaded_filters();
  std::string error;
  std::optional<host::Step> step = host::parse_step(core_filters::kBake, loaded.registry, &error);
  if (!step) return usage_error(cmd, fmt::format("{} (searched: {})", error, searched_directories(loaded)));
  auto set = [&](std::string_view param, const std::string& value, const std::string& flag) {
    if (value.empty()) return true;
    if (std::string problem = step->params.set_text(step->info(), param, value); !problem.empty()) {
      usage_error(cmd, fmt::format("{} {}: {}", flag, value, problem));
      return false;
    }
    return true;
  };
  auto joined = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v)
      s += (s.empty() ? "" : ";") + x;
    return s;
  };
  if (!set(names::kUv, f.uv, "--uv") || !set(names::kResolution, f.resolution, "--resolution") ||
      !set(names::kTexelSize, f.texel_size, "--texel-size") ||
      !set(names::kPadding, f.padding, "--padding") ||
      !set(names::kChartAngle, f.chart_angle, "--chart-angle") ||
      !set(names::kSun, joined(f.suns), "--sun") || !set(names::kPoint, joined(f.points), "--point") ||
      !set(names::kSky, f.sky, "--sky") || !set(names::kAo, f.ao, "--ao") ||
      !set(names::kAoDistance, f.ao_distance, "--ao-distance") ||
      !set(names::kBounces, f.bounces, "--bounces") || !set(names::kSamples, f.samples, "--samples") ||
      !set(names::kExposure, f.exposure, "--exposure") || !set(names::kLights, f.lights, "--lights") ||
      !set(names::kDenoise, f.no_denoise ? "false" : "", "--no-denoise") ||
      !set(names::kHdr, f.hdr ? "true" : "", "--hdr"))
    return kExitUsage;
  // The cross-parameter rules (lights that do not parse, padding against
  // resolution) before any file is read.
  if (std::string problem = step->filter->check(step->params); !problem.empty())
    return usage_error(cmd, problem);

  SessionRequest request;
  request.command = cmd;
  request.in = f.in;
  request.flags = f.output;
  request.plan.steps.push_back(std::move(*step));
  request.report_shape = bake_report;
  return run_session(request);
}

} // namespace

Command register_bake(CLI::App& parent) {
  auto f = std::make_shared<BakeFlags>();
  CLI::App* app = parent.add_subcommand(
      "bake", "Bake the lighting map XVR draws (TS: Y, UV layer 1) with Embree on every core; the PNG pages "
              "are written beside OUT.");
  app->add_option("IN", f->in, "Input AAM file (text or binary, any extension)")->required();
  OutputOptions out = add_output_options(app, f->output);
  app->add_option("--resolution", f->resolution, "Page size in texels (square pages; default 1024)")
      ->type_name("N");
  app->add_option(
         "--texel-size", f->texel_size,
         "World units per texel of generated UVs (default: the smallest at which every chart fits one "
         "page)")
      ->type_name("WORLD");
  app->add_option("--uv", f->uv,
                  "auto (default): keep an object's layer-1 UVs when valid for baking, else generate; keep: "
                  "fail unless valid; generate: always new ones")
      ->type_name("auto|keep|generate");
  app->add_option("--padding", f->padding, "Texels between generated charts (default 2)")->type_name("N");
  app->add_option("--chart-angle", f->chart_angle,
                  "Degrees: generated charts are cut where the surface turns more than this (default 66)")
      ->type_name("DEG");
  app->add_option("--sun", f->suns,
                  "A sun: direction towards it, irradiance E on a surface facing it, colour, angular radius "
                  "in degrees (soft shadows); repeatable")
      ->type_name("DX,DY,DZ:E[:R,G,B][:ANGLE]")
      ->allow_extra_args(false);
  app->add_option("--point", f->points,
                  "A point light: position, intensity I (irradiance I/d^2 facing it), colour, radius (soft "
                  "shadows); repeatable")
      ->type_name("X,Y,Z:I[:R,G,B][:RADIUS]")
      ->allow_extra_args(false);
  app->add_option("--sky", f->sky,
                  "A uniform sky of radiance R,G,B: a texel gets it times its cosine-weighted unoccluded "
                  "fraction")
      ->type_name("R,G,B");
  app->add_option("--ao", f->ao,
                  "Hemisphere rays per texel: the sky's occlusion, the test for texels inside geometry, each "
                  "bounce (default 64; 0: the sky is unoccluded)")
      ->type_name("N");
  app->add_option("--ao-distance", f->ao_distance,
                  "Occluders farther than D do not shadow the sky (default: any distance)")
      ->type_name("D");
  app->add_option("--bounces", f->bounces,
                  "Diffuse interreflections, albedo Di times the Tx image (default 0)")
      ->type_name("N");
  app->add_option("--samples", f->samples, "N x N sub-samples per texel (default 2)")->type_name("N");
  app->add_flag("--no-denoise", f->no_denoise, "Keep the noise of the sky, soft shadows and bounces");
  app->add_option("--exposure", f->exposure,
                  "Multiply texel values by E before 8-bit sRGB encoding (default 1)")
      ->type_name("E");
  app->add_flag("--hdr", f->hdr, "Also write each page as Radiance .hdr (linear values)");
  app->add_option("--lights", f->lights, "A JSON file of lights (schema aamopt-lights/1, see docs/bake.md)")
      ->type_name("FILE");
  app->footer(
      std::string(
          "A texel holds irradiance, linear, not multiplied by the material colour (XVR multiplies):\n"
          "  value = sum over lights of E max(0, n.l) V  +  sky x A  +  bounces\n"
          "With no light at all, the sky is 1,1,1: an ambient-occlusion bake.\n\n"
          "Pages: OUT's stem + _lm<page>.png for generated UVs (scene.aam: scene_lm0.png, ...), and\n"
          "_lm_m<ID>[s<SUB>].png per material for kept ones, beside OUT; every material gets a TS: Y\n"
          "block naming its page (Ch 5, In 1). OUT and the pages are written together or not at all;\n"
          "Ctrl-C writes nothing (exit 130).\n\n"
          "--json REPORT writes aamopt-bake/1: pages, charts, fill, texels baked and filled, rays,\n"
          "seams, per object, and the time of each phase with rays per second (times vary from run\n"
          "to run; the rest is deterministic). The same filter runs as --filter bake:... in\n"
          "optimize and in pipelines (aamopt help bake lists its parameters).\n\n") +
      session_help() +
      "\nExamples:\n"
      "  aamopt bake scene.aam -o lit/scene.aam --sun 0.3,-0.5,0.8:3 --sky 0.4,0.5,0.7 --bounces 1\n"
      "  aamopt bake scene.aam -o ao/scene.aam --resolution 512 --ao 256   (ambient occlusion)\n"
      "  aamopt render lit/scene.aam -o lit.png");
  return {app, [f, out] {
            BakeFlags flags = *f;
            finish_output_flags(out, flags.output);
            return run_bake(flags);
          }};
}

} // namespace aam::cli
