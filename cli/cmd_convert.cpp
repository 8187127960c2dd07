// `aamopt convert IN OUT`: AAM to AAM (re-encode), and AAM to and from OBJ,
// PLY, OFF, STL and glTF (aamio::interop); OBJ, PLY and glTF get render
// normals from the smoothing groups, computed by the normals filter run
// through the host, unless --no-normals.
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
#include <aam/mesh_files.h>
#include <aam/queries.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>

namespace aam::cli {

namespace {

struct ConvertOptions {
  std::string in, out;
  bool binary = false;
  bool text = false;
  std::string eol = "crlf";
  int precision = -1;
  bool in_place = false;
  bool quiet = false;
  bool no_normals = false;
  bool lenient = false;
  // Which of the above were given (CLI11 counts, copied before run).
  bool eol_given = false, precision_given = false;
  // glTF output (docs/gltf.md).
  bool draco = false, meshopt = false, quantize = false, fallback = false;
  std::string bits;        ///< position=14,uv=12,normal=10 (any subset)
  std::string draco_files; ///< directory for one .drc per object
  bool bits_given = false;
};

int usage(std::string_view message) {
  fmt::print(stderr, "aamopt convert: error: {} (see aamopt convert --help)\n", message);
  return kExitUsage;
}

/// Parses --bits "position=14,uv=12,normal=10" (any subset, any order)
/// into `bits`; returns the problem, or "".
std::string parse_bits(const std::string& text, GltfBits* bits) {
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = text.substr(start, comma - start);
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      return fmt::format("--bits: expected NAME=N (position, uv or normal), found '{}'", item);
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    int* slot = name == "position" ? &bits->position
                : name == "uv"     ? &bits->uv
                : name == "normal" ? &bits->normal
                                   : nullptr;
    if (!slot) return fmt::format("--bits: unknown attribute '{}' (expected position, uv or normal)", name);
    const int lo = name == "normal" ? 2 : 1;
    char* end = nullptr;
    const long n = value.empty() ? -1 : std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || n < lo || n > 16)
      return fmt::format("--bits: {} must be a whole number {}..16, found '{}'", name, lo, value);
    *slot = int(n);
    start = comma + 1;
  }
  return "";
}

/// The largest side, in texels, of the lighting maps (TS) the document names
/// and that can be read next to IN; 0 when none can. The glTF writer raises
/// the UV bits to log2 of it + 2, so that quantized lightmap UVs stay
/// within a quarter texel.
int lightmap_resolution(const Document& doc, const std::string& in) {
  const std::string directory = std::filesystem::path(in).parent_path().string();
  int best = 0;
  for (const TextureRef& t : texture_references(doc)) {
    if (t.layer != 1) continue;
    const std::optional<std::string> path = find_texture(directory, t.file);
    std::string why;
    const std::optional<std::string> bytes = path ? read_bytes(*path, &why) : std::nullopt;
    image::Image picture;
    if (bytes && image::decode(*bytes, *path, &picture).ok())
      best = std::max({best, picture.width, picture.height});
  }
  return best;
}

/// What `convert --help` says each format keeps and loses.
const char* formats_help() {
  return "Formats (an input by its content, OUT by its extension, any case):\n"
         "  .aam  AAM, text or binary: everything is kept (materials, both UV layers,\n"
         "        smoothing groups, groups, objects, frames, tracks, unknown lines).\n"
         "  .obj  Wavefront OBJ. Written: frame-0 positions as stored (no TM applied),\n"
         "        triangles, UV layer 0 as `vt` (one per distinct UV) and the normals the\n"
         "        smoothing groups give, as `vn` (unless --no-normals); lost: materials,\n"
         "        UV layer 1 (lighting map), the smoothing masks, groups and objects (all\n"
         "        objects become one mesh), frames 1.., tracks, names. Read: objects (`o`),\n"
         "        groups (`g`, `usemtl`), materials (`mtllib`: Kd, Ka, Ks, d/Tr, Ns, map_Kd),\n"
         "        smoothing groups (`s`), UVs and normals; polygons are triangulated (fan when\n"
         "        convex, ear clipping otherwise), each corner keeping its UV and normal.\n"
         "  .ply  PLY, ASCII or --binary. Written: positions, triangles and per-vertex\n"
         "        normals (vertices split where the smoothing groups give a corner another\n"
         "        normal; unless --no-normals); lost: UV layer 0 too, and all OBJ loses.\n"
         "        Read: positions, faces (fans) and triangle strips, vertex UVs.\n"
         "  .off  OFF: positions and triangles (read: [ST][C][N]OFF, vertex UVs). Lost: as PLY.\n"
         "  .stl  STL, ASCII or --binary: triangles only (corners merged by position when\n"
         "        read back). Lost: as PLY.\n"
         "  .glb  glTF 2.0 binary, .gltf glTF 2.0 JSON (buffer inside as a data: URI):\n"
         "        objects -> named nodes (Par -> hierarchy), one mesh each, one primitive per\n"
         "        (sub-)material; vertices split per distinct corner; NORMAL (the smoothing\n"
         "        groups' normals, unless --no-normals), both UV layers (TEXCOORD_0/1, v\n"
         "        flipped), the masks and group ids as _AAM_SMOOTHING/_AAM_GROUP; Di/Tr/Tx\n"
         "        -> PBR base colour (linear), TS -> MOZ_lightmap. --quantize, --meshopt,\n"
         "        --draco compress (docs/gltf.md). Full frames -> morph targets with a\n"
         "        STEP animation. Lost: tracks; TM/pivot are not applied (node extras).\n"
         "  Floats are written with 9 significant digits: every value reads back exactly.\n"
         "  PLY, OFF and STL read as one object named after the file, no material (MatID\n"
         "  -1), one group (id 0), smoothing mask 0 and no SmGEnabled. An invalid face (an\n"
         "  index out of range or 0, fewer than 3 corners) is an error at its line and\n"
         "  column; --lenient drops such faces and says how many. A file with no faces,\n"
         "  or whose content is none of these formats, is invalid input.\n";
}

/// The render normals for OBJ and PLY: `doc` through the normals filter
/// (unless every group has them already) and, for PLY, which stores one
/// normal per vertex, the split filter by position and normal only. Both run
/// through the host, from the core plugin. Returns an ExitCode; prints why on
/// failure.
int add_render_normals(Document& doc, Format format) {
  bool have = true;
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      have = have && (g.triangles.empty() || g.normal_indices.size() == g.triangles.size());
  std::vector<std::string_view> ids;
  if (!have) ids.push_back(core_filters::kNormals);
  if (format == Format::Ply) ids.push_back(core_filters::kSplit); // glTF's writer splits itself
  if (ids.empty()) return kExitOk;

  const LoadedFilters& loaded = loaded_filters();
  std::vector<host::Step> steps;
  for (std::string_view id : ids) {
    const host::RegisteredFilter* f = loaded.registry.find(id);
    if (!f)
      return usage(
          fmt::format("{} output gets normals from the {} filter, which is not loaded (searched: {}); "
                      "give --no-normals to write it without",
                      format_name(format), id, searched_directories(loaded)));
    steps.push_back(host::default_step(*f));
  }
  if (format == Format::Ply) {
    host::Step& split = steps.back();
    if (std::string problem = split.params.set(split.info(), core_filters::split::kUv, false);
        !problem.empty())
      return usage(problem);
    // note: split leaves SKIN: Y objects alone (their weight lines could
    // not follow new vertices); PLY exports no weights, so drop them.
    for (Object& o : doc.objects)
      o.skin = Skin{};
  }
  const host::RunResult run = host::run_steps(doc, steps);
  if (!run.status.ok()) {
    print_error("convert", run.status.message);
    return run.status.code == Status::Code::Cancelled ? kExitCancelled : kExitInvalidInput;
  }
  return kExitOk;
}

int run_convert(ConvertOptions o) {
  if (o.out.empty()) {
    if (!o.in_place) return usage("OUT is missing (give OUT, or --in-place to rewrite IN)");
    o.out = o.in;
  }
  std::optional<Format> out_format = format_from_path(o.out);
  if (!out_format)
    return usage(fmt::format("{}: unknown output format; expected {}", o.out, known_extensions()));
  if ((o.binary || o.text) && (*out_format == Format::Glb || *out_format == Format::Gltf))
    return usage(fmt::format("{}: glTF's encoding follows the extension (.glb binary, .gltf JSON); drop {}",
                             o.out, o.binary ? "--binary" : "--text"));
  if (o.binary && !format_has_binary(*out_format))
    return usage(
        fmt::format("--binary: {} has no binary encoding (AAM, PLY and STL have)", format_name(*out_format)));
  if (*out_format != Format::Aam && (o.eol_given || o.precision_given))
    return usage(fmt::format("{} applies to AAM output only", o.eol_given ? "--eol" : "--precision"));
  if (o.binary && o.eol_given) return usage("--eol applies to text output only (binary AAM uses LF)");
  const bool gltf = *out_format == Format::Glb || *out_format == Format::Gltf;
  if (o.no_normals && !format_has_normals(*out_format))
    return usage("--no-normals applies to OBJ, PLY and glTF output only (the other formats get no normals)");
  if (!gltf && (o.draco || o.meshopt || o.quantize || o.bits_given || o.fallback || !o.draco_files.empty()))
    return usage("--draco, --meshopt, --quantize, --bits, --fallback and --draco-files apply to glTF output "
                 "(.glb, .gltf) only");
  if (int(o.draco) + int(o.meshopt) + int(o.quantize) > 1)
    return usage("--draco, --meshopt and --quantize exclude one another: give one");
  if (o.fallback && !o.draco) return usage("--fallback applies to --draco only");
  if (!o.draco_files.empty() && !o.draco) return usage("--draco-files needs --draco");
  if (o.bits_given && !o.draco && !o.meshopt && !o.quantize)
    return usage("--bits needs --draco, --meshopt or --quantize (plain glTF output keeps floats)");
  GltfBits bits;
  if (o.bits_given)
    if (std::string problem = parse_bits(o.bits, &bits); !problem.empty()) return usage(problem);
  if (!o.draco_files.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(o.draco_files, ec))
      return usage(fmt::format("--draco-files: {} is not a directory", o.draco_files));
  }

  bool same = o.in == o.out || same_file(o.in, o.out);
  if (same && !o.in_place)
    return usage(fmt::format("{}: IN and OUT are the same file; pass --in-place to rewrite it", o.in));
  if (!same && o.in_place)
    return usage(
        fmt::format("--in-place rewrites IN, but OUT ({}) is another file; drop OUT or --in-place", o.out));

  if (Status s = check_output_path(o.out); !s.ok()) {
    print_status_error(o.out, s);
    return kExitIoError;
  }

  // Read, by what IN is (not by its extension).
  LoadedAam in = load_input(o.in, InputOptions{false, o.lenient});
  print_diagnostics(stderr, in.diagnostics);
  if (!in.document) return in.exit_code;
  Document doc = std::move(*in.document);

  // Write.
  std::string encoding;
  if (*out_format == Format::Aam) {
    WriteOptions w;
    w.encoding = o.binary ? Encoding::Binary : Encoding::Text;
    w.line_end = o.eol == "lf" ? LineEnd::Lf : LineEnd::CrLf;
    w.precision = o.precision;
    if (std::string problem = check_document(doc); !problem.empty()) {
      print_error(o.in, "cannot be written as AAM: " + problem);
      return kExitInvalidInput;
    }
    // The images a glTF embeds go beside OUT, where the FN fields name
    // them and XVR looks for them; all files together or none.
    const std::string text = write_string(doc, w); // FileToWrite views it
    std::vector<FileToWrite> files{{o.out, text}};
    std::vector<std::string> images;
    for (const GltfSideFile& f : in.embedded_files) {
      const std::string path = (std::filesystem::path(o.out).parent_path() / f.name).string();
      if (path == o.in || same_file(o.in, path) || path == o.out || same_file(o.out, path)) {
        print_error(path, "an image the input embeds would overwrite IN or OUT; nothing was written");
        return kExitInvalidInput;
      }
      if (Status s = check_output_path(path); !s.ok()) {
        print_status_error(path, s);
        return kExitIoError;
      }
      files.push_back({path, f.bytes});
      images.push_back(path);
    }
    size_t failed = 0;
    if (Status s = write_files_atomic(files, {}, &failed); !s.ok()) {
      print_status_error(files[std::min(failed, files.size() - 1)].path, s);
      return kExitIoError;
    }
    if (!images.empty() && !o.quiet) fmt::print("{} also wrote: {}\n", o.out, join(images));
    encoding = o.binary ? "binary" : fmt::format("text, {}", o.eol);
  } else {
    MeshWriteOptions write;
    write.binary = o.binary;
    write.normals = !o.no_normals && format_has_normals(*out_format);
    write.gltf.compression = o.draco      ? GltfCompression::Draco
                             : o.meshopt  ? GltfCompression::Meshopt
                             : o.quantize ? GltfCompression::Quantize
                                          : GltfCompression::None;
    write.gltf.bits = bits;
    write.gltf.draco_fallback = o.fallback;
    write.gltf.generator_version = AAMOPT_VERSION;
    if (gltf && write.gltf.compression != GltfCompression::None)
      write.gltf.lightmap_resolution = lightmap_resolution(doc, o.in);
    write.drc_directory = o.draco_files;
    // Textures are embedded from where XVR looks for them: beside IN.
    std::vector<std::string> left_out;
    if (gltf) {
      write.gltf.texture_directory = std::filesystem::path(o.in).parent_path().string();
      if (write.gltf.texture_directory.empty()) write.gltf.texture_directory = ".";
      write.notes = &left_out;
    }
    const std::vector<std::string> lost = conversion_losses(doc, *out_format);
    // note: the normals go to a copy: the summary line counts what was read.
    std::optional<Document> lit;
    if (write.normals) {
      lit = doc;
      if (int code = add_render_normals(*lit, *out_format); code != kExitOk) return code;
    }
    if (Status s = write_mesh_file(lit ? *lit : doc, o.out, *out_format, write); !s.ok()) {
      print_status_error(o.out, s);
      return s.code == Status::Code::IoError ? kExitIoError : kExitInvalidInput;
    }
    if (!lost.empty() && !o.quiet)
      print_note(o.out, fmt::format("{} does not keep: {}", format_name(*out_format), join(lost)));
    if (!o.quiet)
      for (const std::string& note : left_out)
        print_note(o.in, note);
    if (gltf)
      encoding = o.draco      ? (o.fallback ? "Draco with fallback" : "Draco")
                 : o.meshopt  ? "meshopt"
                 : o.quantize ? "quantized"
                              : "plain";
    else
      encoding = format_has_binary(*out_format) ? (o.binary ? "binary" : "ASCII") : "ASCII";
  }
  if (!o.quiet)
    fmt::print("{} -> {} ({} {}): {}, {}, {}\n", o.in, o.out, format_name(*out_format), encoding,
               plural(doc.objects.size(), "object", "objects"),
               plural(doc.vertex_count(), "vertex", "vertices"),
               plural(doc.triangle_count(), "triangle", "triangles"));
  return kExitOk;
}

} // namespace

Command register_convert(CLI::App& parent) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* app = parent.add_subcommand(
      "convert",
      "Re-encode an AAM file, or convert AAM to and from OBJ, PLY, OFF, STL and glTF (.glb, .gltf).");
  app->add_option("IN", options->in,
                  "Input file: AAM, OBJ, PLY, OFF, STL or glTF, read as what its content is")
      ->required();
  app->add_option("OUT", options->out, "Output file, format from its extension (omit with --in-place)");
  CLI::Option* binary = app->add_flag("--binary", options->binary, "Binary encoding (AAM, PLY, STL)");
  CLI::Option* text = app->add_flag("--text", options->text, "Text encoding (the default)");
  binary->excludes(text);
  text->excludes(binary);
  CLI::Option* eol =
      app->add_option("--eol", options->eol, "Line ends of text AAM output: crlf (default) or lf")
          ->check(CLI::IsMember({"crlf", "lf"}, CLI::ignore_case));
  CLI::Option* precision =
      app->add_option("--precision", options->precision,
                      "Decimals of every float in AAM output, 0..20 (default: the shortest text that "
                      "reads back to the identical float; 4 is the exporters' style and may round)")
          ->check(CLI::Range(0, 20));
  app->add_flag("--in-place", options->in_place, "Allow OUT to be IN (or omit OUT): rewrite IN atomically");
  app->add_flag("--no-normals", options->no_normals,
                "OBJ and PLY output without normals (by default they get the render normals of the "
                "smoothing groups: OBJ `vn` per corner, PLY `nx ny nz` per vertex)");
  app->add_flag("--lenient", options->lenient,
                "OBJ, PLY, OFF input: drop invalid faces (counted in a warning) instead of failing");
  CLI::Option* draco = app->add_flag("--draco", options->draco,
                                     "glTF: KHR_draco_mesh_compression, one Draco stream per primitive");
  CLI::Option* meshopt = app->add_flag("--meshopt", options->meshopt,
                                       "glTF: EXT_meshopt_compression over KHR_mesh_quantization attributes");
  CLI::Option* quantize = app->add_flag("--quantize", options->quantize,
                                        "glTF: KHR_mesh_quantization (16-bit and 8-bit attributes)");
  draco->excludes(meshopt)->excludes(quantize);
  meshopt->excludes(draco)->excludes(quantize);
  quantize->excludes(draco)->excludes(meshopt);
  CLI::Option* bits =
      app->add_option("--bits", options->bits,
                      "glTF quantization bits, e.g. position=14,uv=12,normal=10 (the defaults; "
                      "each 1..16, normal 2..16)");
  app->add_flag("--fallback", options->fallback,
                "glTF --draco: also uncompressed data (KHR_draco_mesh_compression then not required)");
  app->add_option("--draco-files", options->draco_files,
                  "glTF --draco: also one .drc per object into this directory (draco_decoder reads them)");
  app->add_flag("-q,--quiet", options->quiet, "Print nothing on success");
  app->footer(std::string(formats_help()) +
              "\nAAM output is text with CR LF line ends (the exporters' style) unless --binary or\n"
              "--eol lf is given, whatever the input's encoding, so converting text -> binary -> text\n"
              "gives back the same bytes. Output goes to a temporary file in OUT's directory that is\n"
              "renamed over OUT, so OUT is either the old file or the complete new one. IN is never\n"
              "overwritten: IN and OUT naming the same file is a usage error (exit 2) without\n"
              "--in-place. On success one summary line goes to stdout; what OUT's format drops is\n"
              "a note on stderr. Exit 1 when IN is invalid, 3 when IN cannot be read or OUT\n"
              "cannot be written.\n\n"
              "Normals: unless --no-normals, OBJ and PLY output gets the render normals of the\n"
              "smoothing groups (3ds Max rules: faces whose masks share a bit are smoothed\n"
              "together, mask 0 is flat, vertices at the same position count as one; without\n"
              "SmGEnabled a 45-degree crease angle decides), as `aamopt optimize --normals` computes\n"
              "them. OBJ: one `vn` per distinct normal, faces `f v/vt/vn` (or `f v//vn`), the\n"
              "vertices unchanged. PLY keeps normals per vertex only (`nx ny nz`), so its vertices\n"
              "are split by normal: one per distinct (position, normal). OFF and STL get none\n"
              "(STL keeps its facet normals, computed from each triangle).\n\n"
              "Examples:\n"
              "  aamopt convert scene.aam scene-bin.aam --binary\n"
              "  aamopt convert scene.aam --in-place --precision 4\n"
              "  aamopt convert scene.aam scene.obj\n"
              "  aamopt convert scene.aam scene.ply --binary --no-normals\n"
              "  aamopt convert scan.ply scan.aam\n"
              "  aamopt convert scene.aam scene.glb --draco --bits position=16,uv=14");
  return {app, [options, eol, precision, bits] {
            ConvertOptions o = *options;
            o.bits_given = bits->count() > 0;
            o.eol_given = eol->count() > 0;
            o.precision_given = precision->count() > 0;
            for (char& c : o.eol)
              c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            return run_convert(o);
          }};
}

} // namespace aam::cli
