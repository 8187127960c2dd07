// `aamopt render IN -o OUT.png`: a picture of an asset (aam_render), with
// the render normals of its smoothing groups computed by the normals filter
// run through the host (on a copy), its textures and its lighting maps.
#include "command.h"
#include "exit_codes.h"
#include "input.h"
#include "messages.h"
#include "output.h"
#include "plugins.h"
#include "text.h"

#include <aam/core_filter_names.h>
#include <aam/host/run.h>
#include <aam/image/image.h>
#include <aam/render/render.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace aam::cli {

namespace {

struct RenderFlags {
  std::string in, out;
  std::string size = "800x600";
  std::string view = "30,25";
  std::string up = "z";
  std::string background;
  bool no_lightmap = false;
  bool lightmap_only = false;
  bool supersample = false;
  bool lenient = false;
  bool quiet = false;
};

int usage(std::string_view message) {
  fmt::print(stderr, "aamopt render: error: {} (see aamopt render --help)\n", message);
  return kExitUsage;
}

std::string lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The numbers of "a,b,c" (exactly `count`, finite), or false.
bool parse_numbers(const std::string& text, size_t count, std::vector<double>* out) {
  out->clear();
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string piece = text.substr(at, comma - at);
    char* end = nullptr;
    const double v = std::strtod(piece.c_str(), &end);
    if (piece.empty() || end != piece.c_str() + piece.size() || !std::isfinite(v)) return false;
    out->push_back(v);
    at = comma + 1;
  }
  return out->size() == count;
}

/// "WxH" into the options; "" or a message.
std::string parse_size(const std::string& text, render::RenderOptions* o) {
  const size_t x = lower(text).find('x');
  const std::string problem =
      fmt::format("--size {}: expected WxH, two whole numbers 1..{} such as 800x600, "
                  "at most {} Mpixels",
                  text, render::RenderOptions::kMaxSide, render::RenderOptions::kMaxPixels >> 20);
  if (x == std::string::npos) return problem;
  long long wh[2];
  const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
  for (int i = 0; i < 2; ++i) {
    if (parts[i].empty() || parts[i].size() > 6 ||
        !std::all_of(parts[i].begin(), parts[i].end(), [](char c) { return c >= '0' && c <= '9'; }))
      return problem;
    wh[i] = std::stoll(parts[i]);
    if (wh[i] < 1 || wh[i] > render::RenderOptions::kMaxSide) return problem;
  }
  if (wh[0] * wh[1] > render::RenderOptions::kMaxPixels) return problem;
  o->width = static_cast<int>(wh[0]);
  o->height = static_cast<int>(wh[1]);
  return {};
}

/// The render normals (normals filter, through the host) on `doc` unless
/// every group has them. Returns an ExitCode; without the filter, a note
/// and flat faces (kExitOk).
int add_normals(Document& doc, const std::string& in, bool quiet) {
  bool have = true;
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      have = have && (g.triangles.empty() || g.normal_indices.size() == g.triangles.size());
  if (have) return kExitOk;
  const LoadedFilters& loaded = loaded_filters();
  const host::RegisteredFilter* normals = loaded.registry.find(core_filters::kNormals);
  if (!normals) {
    if (!quiet)
      print_note(in, fmt::format("the {} filter is not loaded (searched: {}); drawing flat faces",
                                 core_filters::kNormals, searched_directories(loaded)));
    return kExitOk;
  }
  const host::RunResult run = host::run_steps(doc, {host::default_step(*normals)});
  if (!run.status.ok()) {
    if (run.status.code == Status::Code::Cancelled) {
      print_error(in, "cancelled; nothing was written");
      return kExitCancelled;
    }
    print_error(in, run.status.message);
    return kExitInvalidInput;
  }
  return kExitOk;
}

/// The note for a texture the picture could not use, at its FN: tag.
Diagnostic texture_note(const std::string& in, const render::TextureNote& t) {
  Diagnostic d;
  d.severity = Severity::Note;
  d.file = in;
  d.line = t.position.line;
  d.column = t.position.column;
  d.offset = t.position.offset;
  const bool missing = t.problem.rfind("not found", 0) == 0;
  d.found = fmt::format("texture file '{}' ({} {}) {}; drawn with {}", printable(t.file), t.material,
                        t.layer == 0 ? "Tx" : "TS",
                        missing ? "not found next to the file" : "cannot be used: " + printable(t.problem),
                        t.layer == 0 ? "the material's colour" : "the head light");
  return d;
}

int run_render(const RenderFlags& f) {
  render::RenderOptions options;
  if (std::string problem = parse_size(f.size, &options); !problem.empty()) return usage(problem);
  std::vector<double> numbers;
  if (!parse_numbers(f.view, 2, &numbers) || numbers[1] < -90 || numbers[1] > 90)
    return usage(fmt::format("--view {}: expected AZ,EL in degrees, such as 30,25 (EL in -90..90)", f.view));
  options.azimuth = numbers[0];
  options.elevation = numbers[1];
  if (!f.background.empty()) {
    if (!parse_numbers(f.background, 3, &numbers) ||
        std::any_of(numbers.begin(), numbers.end(), [](double v) { return v < 0 || v > 1; }))
      return usage(fmt::format("--background {}: expected R,G,B, each 0..1, such as 1,1,1", f.background));
    options.background = Color{float(numbers[0]), float(numbers[1]), float(numbers[2])};
  }
  options.up = lower(f.up) == "y" ? render::UpAxis::Y : render::UpAxis::Z;
  options.lightmap = f.lightmap_only ? render::Lightmap::Only
                     : f.no_lightmap ? render::Lightmap::Off
                                     : render::Lightmap::On;
  options.supersample = f.supersample;

  const std::string ext = lower(std::filesystem::path(f.out).extension().string());
  if (ext != ".png" && ext != ".hdr")
    return usage(fmt::format("{}: unknown picture format; expected .png (or .hdr for linear values)", f.out));
  if (f.in == f.out || same_file(f.in, f.out))
    return usage(fmt::format("{}: IN and OUT are the same file", f.in));
  if (Status s = check_output_path(f.out); !s.ok()) {
    print_status_error(f.out, s);
    return kExitIoError;
  }

  host::install_interrupt_handler();
  LoadedAam in = load_input(f.in, InputOptions{false, f.lenient});
  print_diagnostics(stderr, in.diagnostics);
  if (!in.document) return in.exit_code;
  const Document& doc = *in.document;
  // note: the normals go to a copy: the summary line counts what was read.
  Document lit = doc;
  if (int code = add_normals(lit, f.in, f.quiet); code != kExitOk) return code;

  options.texture_directory = std::filesystem::path(f.in).parent_path().string();
  image::Image picture;
  render::RenderReport report;
  if (Status s = render::render(lit, options, &picture, &report); !s.ok()) {
    print_error(f.in, s.message);
    return s.code == Status::Code::InvalidInput ? kExitInvalidInput : kExitIoError;
  }
  if (!f.quiet) {
    std::vector<Diagnostic> notes;
    for (const render::TextureNote& t : report.notes)
      notes.push_back(texture_note(f.in, t));
    print_diagnostics(stderr, notes);
  }
  const std::string bytes = ext == ".png" ? image::encode_png(picture, 1.0) : image::encode_hdr(picture);
  if (host::interrupt_requested()) {
    print_error(f.in, "cancelled; " + f.out + " was not written");
    return kExitCancelled;
  }
  if (Status s = write_bytes_atomic(f.out, bytes); !s.ok()) {
    print_status_error(f.out, s);
    return kExitIoError;
  }
  if (!f.quiet) {
    std::string maps;
    if (report.textures > 0) maps += ", " + plural(report.textures, "texture", "textures");
    if (report.lighting_maps > 0)
      maps += ", " + plural(report.lighting_maps, "lighting map", "lighting maps");
    fmt::print("{} -> {} ({} {}x{}, view {},{}): {}, {}{}\n", f.in, f.out, ext == ".png" ? "PNG" : "HDR",
               options.width, options.height, options.azimuth, options.elevation,
               plural(doc.objects.size(), "object", "objects"),
               plural(report.triangles, "triangle", "triangles"), maps);
  }
  return kExitOk;
}

} // namespace

Command register_render(CLI::App& parent) {
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* app = parent.add_subcommand("render", "Draw a picture of an asset (PNG), with its textures and "
                                                  "lighting maps.");
  app->add_option("IN", flags->in, "Input file: AAM, OBJ, PLY, OFF, STL or glTF, read as what its content is")
      ->required();
  app->add_option("-o,--output", flags->out, "The picture: OUT.png (or OUT.hdr: linear RGBE)")->required();
  app->add_option("--size", flags->size, "Picture size WxH in pixels (default 800x600)");
  app->add_option("--view", flags->view,
                  "View direction AZ,EL in degrees (default 30,25): azimuth around the up axis from the "
                  "front, elevation above the horizon (-90..90)");
  app->add_option("--up", flags->up, "The asset's up axis: z (default, 3ds Max) or y")
      ->check(CLI::IsMember({"z", "y"}, CLI::ignore_case));
  CLI::Option* no_lightmap = app->add_flag("--no-lightmap", flags->no_lightmap,
                                           "Ignore the lighting maps (TS): head light everywhere");
  CLI::Option* only = app->add_flag("--lightmap-only", flags->lightmap_only,
                                    "Show only the lighting maps (on white; head light where there is none)");
  no_lightmap->excludes(only);
  only->excludes(no_lightmap);
  app->add_option("--background", flags->background,
                  "Background colour R,G,B, sRGB 0..1 as the picture shows it (default 0.25,0.25,0.28)");
  app->add_flag("--supersample", flags->supersample, "2x2 rays per pixel: smoother edges, 4x the rays");
  app->add_flag("--lenient", flags->lenient,
                "OBJ, PLY, OFF input: drop invalid faces (counted in a warning) instead of failing");
  app->add_flag("-q,--quiet", flags->quiet, "Print nothing on success (no summary line, no notes)");
  app->footer(
      "What the picture shows: the frame-0 triangles of every object (positions as stored, no TM),\n"
      "both sides of each, with the render normals of the smoothing groups (the normals filter, as\n"
      "`optimize --normals` computes them; flat faces, with a note, when the filter is not loaded).\n"
      "Each group has its material (a multi-material's sub-material by group id): its Tx texture\n"
      "through UV layer 0, else its Di colour, else grey. Where the material has a lighting map (TS)\n"
      "and the group a UV layer 1, the colour is multiplied by it, as XVR does; elsewhere a head\n"
      "light shines from the camera: colour * (0.1 + 0.9 * max(0, n.l)). Material colours are taken\n"
      "as the sRGB values XVR puts on screen; shading is done in linear light and the PNG is sRGB.\n"
      "Texture names are looked up next to IN (without case, backslashes as separators); one that is\n"
      "missing or cannot be decoded (BMP, TGA, JPG, PNG are read) is a note at its FN: line, and the\n"
      "picture uses the colour (or the head light) instead: still exit 0.\n\n"
      "The camera frames the box of the triangles automatically: it looks at the box's centre from\n"
      "AZ,EL (azimuth 0 = from the front, i.e. from -Y for Z-up and from +Z for Y-up; positive turns\n"
      "towards +X; elevation positive looks down), with a 30-degree vertical field of view, as close\n"
      "as the box allows, its projection centred and filling at most 90 % of the picture. A negative\n"
      "azimuth is written --view=-45,20.\n\n"
      "The same input and options give the same bytes, whatever the number of cores. OUT is written\n"
      "to a temporary file in its directory and renamed over it; an existing OUT that is not a\n"
      "regular file (a FIFO, a device) is refused before IN is read. On success one summary line\n"
      "goes to stdout. Exit 1 when IN is invalid, 2 for a bad command line, 3 when IN cannot be\n"
      "read or OUT cannot be written.\n\n"
      "Examples:\n"
      "  aamopt render scene.aam -o scene.png\n"
      "  aamopt render scene.aam -o top.png --view 0,90 --size 512x512\n"
      "  aamopt render scene.aam -o light.png --lightmap-only\n"
      "  aamopt render scan.ply -o scan.png --up y --supersample");
  return {app, [flags] { return run_render(*flags); }};
}

} // namespace aam::cli
