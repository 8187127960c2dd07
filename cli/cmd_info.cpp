// `aamopt info FILE [--json]`: what an AAM file holds.
#include "command.h"
#include "exit_codes.h"
#include "info_json.h"
#include "input.h"
#include "messages.h"
#include "text.h"

#include <aam/host/json_values.h>

#include <fmt/format.h>

#include <memory>

namespace aam::cli {

namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  bool lenient = false;
};

std::string box_text(const Box& box) {
  if (box.empty) return "empty";
  return fmt::format("({}, {}, {}) .. ({}, {}, {})", box.min.x, box.min.y, box.min.z, box.max.x, box.max.y,
                     box.max.z);
}

class HumanReport {
public:
  HumanReport(const Document& doc, const std::vector<CheckedTexture>& textures)
      : doc_(doc), textures_(textures) {}

  void print(const std::string& path, const std::string& reader) {
    fmt::print("{}\n", path);
    fmt::print("  read by:    {}\n", reader);
    fmt::print("  header:     {}\n", doc_.header == Header::None ? "none" : header_tag(doc_.header));
    fmt::print("  encoding:   {}, {} line ends\n", encoding_name(doc_.encoding),
               doc_.encoding == Encoding::Binary ? "lf" : line_end_name(doc_.line_end));
    fmt::print("  geometry:   {}smoothing groups, NFrames {}, animation {}, {}\n",
               doc_.smoothing_groups_enabled ? "" : "no ", doc_.frame_count,
               animation_mode_name(doc_.animation_mode),
               plural(doc_.frame_labels.size(), "frame block", "frame blocks"));
    fmt::print("  materials:  {}\n", doc_.materials.size());
    for (const Material& m : doc_.materials)
      material(m, fmt::format("Mat# {}", m.id), 4);
    fmt::print("  objects:    {}\n", doc_.objects.size());
    Box total;
    for (const Object& o : doc_.objects) {
      object(o);
      total.add(object_box(o));
    }
    fmt::print("  total:      {}, {}, {}\n", plural(doc_.vertex_count(), "vertex", "vertices"),
               plural(texture_vertex_count(doc_), "texture vertex", "texture vertices"),
               plural(doc_.triangle_count(), "triangle", "triangles"));
    fmt::print("  bbox:       {}\n", box_text(total));
  }

private:
  void texture(const TextureSlot& slot, const char* tag, int indent) {
    if (slot.flag != Flag::Yes) return;
    std::string file = slot.texture.file ? printable(*slot.texture.file) : "(no FN:)";
    std::string state;
    if (slot.texture.file && !slot.texture.file->empty() && next_ < textures_.size())
      state = textures_[next_++].exists ? "" : " (missing)";
    std::string channel = slot.texture.channel ? fmt::format(", channel {}", *slot.texture.channel) : "";
    fmt::print("{:{}}{} {}{}{}\n", "", indent, tag, file, channel, state);
  }

  void material(const Material& m, const std::string& label, int indent) {
    fmt::print("{:{}}{} \"{}\" ({})\n", "", indent, label, printable(m.name.value_or("")),
               printable(m.class_name.value_or("no class")));
    texture(m.primary, "Tx:", indent + 2);
    texture(m.secondary, "TS:", indent + 2);
    if (m.sub_materials)
      for (const Material& s : *m.sub_materials)
        material(s, fmt::format("Sub {}", s.id), indent + 2);
  }

  void object(const Object& o) {
    fmt::print("    Obj {} \"{}\" (parent {}, MatID {}): {}, {}, {} in {}\n", o.id, printable(o.name),
               o.parent, o.material_id, plural(o.positions.size(), "vertex", "vertices"),
               plural(o.tex_coords.size(), "texture vertex", "texture vertices"),
               plural(o.triangle_count(), "triangle", "triangles"),
               plural(o.groups.size(), "group", "groups"));
    for (const Group& g : o.groups) {
      const int streams = g.tex_stream_count();
      const std::array<int, 2> stream_layer = stream_layers(doc_, o, g);
      std::string layers;
      for (int s = 0; s < streams; ++s)
        layers += fmt::format("{}{}", s ? ", " : "", stream_layer[static_cast<size_t>(s)]);
      fmt::print("      group {}: {}, {}{}\n", g.id, plural(g.triangles.size(), "triangle", "triangles"),
                 plural(static_cast<size_t>(streams), "UV stream", "UV streams"),
                 streams ? " (layer " + layers + ")" : "");
    }
    if (!o.frame_positions.empty()) fmt::print("      frames: {}\n", 1 + o.frame_positions.size());
    for (const Track& t : o.tracks)
      fmt::print("      track {}: {}\n", track_tag(t.kind), plural(t.key_count(), "key", "keys"));
    fmt::print("      bbox: {}\n", box_text(object_box(o)));
  }

  const Document& doc_;
  const std::vector<CheckedTexture>& textures_;
  size_t next_ = 0;
};

int run_info(const InfoOptions& options) {
  LoadedAam in = load_input(options.file, InputOptions{false, options.lenient});
  if (!in.document) {
    print_diagnostics(stderr, in.diagnostics);
    return in.exit_code;
  }
  const Document& doc = *in.document;
  const std::vector<CheckedTexture> textures = check_textures(doc, in.path);
  if (options.json) {
    nlohmann::ordered_json j = info_json(doc, textures, in.diagnostics);
    j["format"] = format_key(in.format);
    j["reader"] = in.reader;
    fmt::print("{}\n", host::json_text(j));
    return kExitOk;
  }
  HumanReport(doc, textures).print(in.path, in.reader);
  std::vector<Diagnostic> messages = in.diagnostics;
  for (const CheckedTexture& t : textures)
    if (!t.exists) messages.push_back(missing_texture_note(in.path, t));
  if (!messages.empty()) {
    fmt::print("  diagnostics:\n");
    for (const Diagnostic& d : messages)
      fmt::print("    {}\n", d.format());
  }
  return kExitOk;
}

} // namespace

Command register_info(CLI::App& parent) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* app = parent.add_subcommand(
      "info", "Describe an AAM file: header, encoding, materials, objects, counts, bounding boxes.");
  app->add_option("FILE", options->file,
                  "The file: AAM (text or binary), OBJ, PLY, OFF or STL, by its content")
      ->required();
  app->add_flag("--json", options->json, "Print JSON instead (shape: docs/cli.md, key \"schema\")");
  app->add_flag("--lenient", options->lenient,
                "OBJ, PLY, OFF input: drop invalid faces (counted in a warning) instead of failing");
  app->footer("Prints the header and encoding, the materials with their sub-materials and textures\n"
              "(a texture file missing next to FILE is a note, never a failure), each object with\n"
              "its vertex, texture-vertex, triangle and group counts, UV streams per group, frames\n"
              "and animation tracks, and the bounding box of the frame-0 positions as stored.\n"
              "Reader warnings are listed at the end. Exit 1 when FILE has an error (printed on\n"
              "stderr as FILE:LINE:COL: error: ...), 3 when it cannot be read.\n\n"
              "Example:\n"
              "  aamopt info scene.aam\n"
              "  aamopt info --json scene.aam > scene.json");
  return {app, [options] { return run_info(*options); }};
}

} // namespace aam::cli
