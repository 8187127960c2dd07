// `aamopt convert IN OUT`: AAM to AAM (re-encode), and AAM to and from OBJ,
// PLY, OFF and STL through OpenMesh; OBJ and PLY get render normals from the
// smoothing groups (the normals filter's function) unless --no-normals.
#include "command.h"
#include "exit_codes.h"
#include "formats.h"
#include "input.h"
#include "mesh_io.h"
#include "messages.h"
#include "output.h"

#include <fmt/format.h>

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
  // Which of the above were given (CLI11 counts, copied before run).
  bool eol_given = false, precision_given = false;
};

int usage(std::string_view message) {
  fmt::print(stderr, "aamopt convert: error: {} (see aamopt convert --help)\n", message);
  return kExitUsage;
}

std::string plural(size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

std::string join(const std::vector<std::string>& parts) {
  std::string s;
  for (size_t i = 0; i < parts.size(); ++i)
    s += (i ? ", " : "") + parts[i];
  return s;
}

int run_convert(ConvertOptions o) {
  if (o.out.empty()) {
    if (!o.in_place) return usage("OUT is missing (give OUT, or --in-place to rewrite IN)");
    o.out = o.in;
  }
  std::optional<Format> in_format = format_from_path(o.in);
  std::optional<Format> out_format = format_from_path(o.out);
  if (!in_format)
    return usage(fmt::format("{}: unknown input format; expected {}", o.in, known_extensions()));
  if (!out_format)
    return usage(fmt::format("{}: unknown output format; expected {}", o.out, known_extensions()));
  if (o.binary && !format_has_binary(*out_format))
    return usage(
        fmt::format("--binary: {} has no binary encoding (AAM, PLY and STL have)", format_name(*out_format)));
  if (*out_format != Format::Aam && (o.eol_given || o.precision_given))
    return usage(fmt::format("{} applies to AAM output only", o.eol_given ? "--eol" : "--precision"));
  if (o.binary && o.eol_given) return usage("--eol applies to text output only (binary AAM uses LF)");
  if (o.no_normals && *out_format != Format::Obj && *out_format != Format::Ply)
    return usage("--no-normals applies to OBJ and PLY output only (the other formats get no normals)");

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

  // Read.
  Document doc;
  if (*in_format == Format::Aam) {
    LoadedAam in = load_aam(o.in, false);
    print_diagnostics(stderr, in.diagnostics);
    if (!in.document) return in.exit_code;
    doc = std::move(*in.document);
  } else {
    std::string name = std::filesystem::path(o.in).stem().string();
    if (Status s = read_mesh_document(o.in, *in_format, name, &doc); !s.ok()) {
      print_status_error(o.in, s);
      return s.code == Status::Code::IoError ? kExitIoError : kExitInvalidInput;
    }
  }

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
    if (Status s = write_bytes_atomic(o.out, write_string(doc, w)); !s.ok()) {
      print_status_error(o.out, s);
      return kExitIoError;
    }
    encoding = o.binary ? "binary" : fmt::format("text, {}", o.eol);
  } else {
    if (Status s = write_mesh_document(doc, o.out, *out_format, o.binary, !o.no_normals); !s.ok()) {
      print_status_error(o.out, s);
      return kExitIoError;
    }
    std::vector<std::string> lost = conversion_losses(doc, *out_format);
    if (!lost.empty() && !o.quiet)
      print_note(o.out, fmt::format("{} does not keep: {}", format_name(*out_format), join(lost)));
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
      "convert", "Re-encode an AAM file, or convert AAM to and from OBJ, PLY, OFF, STL.");
  app->add_option("IN", options->in, "Input file; its format comes from its extension")->required();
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
              "  aamopt convert scan.ply scan.aam");
  return {app, [options, eol, precision] {
            ConvertOptions o = *options;
            o.eol_given = eol->count() > 0;
            o.precision_given = precision->count() > 0;
            for (char& c : o.eol)
              c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            return run_convert(o);
          }};
}

} // namespace aam::cli
