// Round trips of generated documents through every encoding, and the reader's
// tolerance for layout variations of the same text (line ends, tabs, spaced
// tags, wrapped numbers, braces, opaque lines, SHADERS), with strict mode
// turning each tolerated oddity into an error at the same place.
#include <aam/aamio.h>

#include "generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace aam {
namespace {

using testing::make_character_all_tracks;
using testing::make_full_animation;
using testing::make_large_mesh;
using testing::make_nested_multimaterial;

// ---- helpers ----------------------------------------------------------------

WriteOptions text_options(LineEnd eol, int precision = -1) {
  WriteOptions o;
  o.encoding = Encoding::Text;
  o.line_end = eol;
  o.precision = precision;
  return o;
}

WriteOptions binary_options() {
  WriteOptions o;
  o.encoding = Encoding::Binary;
  return o;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  size_t pos = 0;
  while ((pos = s.find(from, pos)) != std::string::npos) {
    s.replace(pos, from.size(), to);
    pos += to.size();
  }
  return s;
}

std::vector<std::string> split_lines(const std::string& lf_text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < lf_text.size()) {
    size_t nl = lf_text.find('\n', start);
    if (nl == std::string::npos) nl = lf_text.size();
    lines.push_back(lf_text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines)
    out += l + "\n";
  return out;
}

std::string strip_indent(const std::string& line) {
  size_t i = line.find_first_not_of(" \t");
  return i == std::string::npos ? std::string() : line.substr(i);
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

/// Index of the n-th line (from 0) whose text without indentation starts with
/// `prefix`; fails the test when there is none.
size_t find_line(const std::vector<std::string>& lines, const std::string& prefix, int nth = 0) {
  for (size_t i = 0; i < lines.size(); ++i)
    if (starts_with(strip_indent(lines[i]), prefix) && nth-- == 0) return i;
  ADD_FAILURE() << "no line starting with '" << prefix << "'";
  return 0;
}

/// Every diagnostic of a read, one per line, for failure messages.
std::string all_diagnostics(const ReadResult& r) {
  std::string out;
  for (const Diagnostic& d : r.diagnostics)
    out += d.format() + "\n";
  return out;
}

/// Reads bytes and asserts a clean read (no diagnostic at all).
Document read_clean(const std::string& bytes, const ReadOptions& options = {}) {
  ReadResult r = read_memory(bytes, options);
  EXPECT_TRUE(r.ok()) << (r.error() ? r.error()->format() : "");
  EXPECT_TRUE(r.diagnostics.empty()) << all_diagnostics(r);
  return r.ok() ? std::move(*r.document) : Document{};
}

/// Calls f(float&) on every float of a document, in a fixed order. Works on
/// const documents too (f then receives const float&).
template <class Doc, class F> void visit_floats(Doc& doc, F&& f) {
  auto opt = [&](auto& v) {
    if (v) f(*v);
  };
  auto color = [&](auto& c) {
    if (c) {
      f(c->r);
      f(c->g);
      f(c->b);
    }
  };
  auto texture = [&](auto& t) {
    for (auto* v : {&t.intensity, &t.u_angle, &t.v_angle, &t.w_angle, &t.u_offset, &t.v_offset, &t.u_tiling,
                    &t.v_tiling})
      opt(*v);
  };
  std::function<void(decltype(doc.materials[0])&)> material = [&](auto& m) {
    color(m.ambient);
    color(m.diffuse);
    color(m.specular);
    opt(m.transparency);
    opt(m.shininess);
    opt(m.wire_size);
    texture(m.primary.texture);
    texture(m.secondary.texture);
    if (m.sub_materials)
      for (auto& s : *m.sub_materials)
        material(s);
  };
  for (auto& m : doc.materials)
    material(m);
  for (auto& o : doc.objects) {
    if (o.pivot)
      for (auto& v : *o.pivot)
        f(v);
    if (o.transform)
      for (auto& v : *o.transform)
        f(v);
    for (auto& p : o.positions) {
      f(p.x);
      f(p.y);
      f(p.z);
    }
    for (auto& frame : o.frame_positions)
      for (auto& p : frame) {
        f(p.x);
        f(p.y);
        f(p.z);
      }
    if (o.colors)
      for (auto& c : *o.colors) {
        f(c.r);
        f(c.g);
        f(c.b);
      }
    for (auto& t : o.tex_coords) {
      f(t.x);
      f(t.y);
    }
    for (auto& t : o.tracks)
      for (auto& v : t.values)
        f(v);
  }
}

// ---- the generated documents --------------------------------------------------

struct GeneratedCase {
  const char* name;
  std::function<Document()> make;
};

std::vector<GeneratedCase> generated_cases() {
  return {
      {"LargeMesh5k", [] { return make_large_mesh(5000, 1); }},
      {"LargeMeshTiny", [] { return make_large_mesh(1, 2); }},
      {"LargeMeshWide", [] { return make_large_mesh(20000, 77); }},
      {"Character", [] { return make_character_all_tracks(1); }},
      {"CharacterSeed9", [] { return make_character_all_tracks(9); }},
      {"Nested3x3", [] { return make_nested_multimaterial(3, 3); }},
      {"NestedFlat", [] { return make_nested_multimaterial(0, 1); }},
      {"NestedDeep64", [] { return make_nested_multimaterial(64, 1); }},
      {"FullAnimation", [] { return make_full_animation(6, 50, 3); }},
      {"FullAnimationOneFrame", [] { return make_full_animation(1, 3, 4); }},
      {"FullAnimationNoTriangles", [] { return make_full_animation(3, 2, 5); }},
  };
}

class Generated : public ::testing::TestWithParam<GeneratedCase> {};

INSTANTIATE_TEST_SUITE_P(All, Generated, ::testing::ValuesIn(generated_cases()),
                         [](const ::testing::TestParamInfo<GeneratedCase>& info) { return info.param.name; });

TEST_P(Generated, IsValidAndDeterministic) {
  const Document a = GetParam().make();
  const Document b = GetParam().make();
  EXPECT_EQ(check_document(a), "");
  EXPECT_EQ(first_difference(a, b), "");
  EXPECT_EQ(write_string(a), write_string(b));
}

TEST_P(Generated, RoundTripsInEveryEncoding) {
  const Document doc = GetParam().make();
  struct Variant {
    const char* name;
    WriteOptions options;
    Encoding encoding;
    LineEnd line_end;
  };
  const Variant variants[] = {
      {"text CR LF", text_options(LineEnd::CrLf), Encoding::Text, LineEnd::CrLf},
      {"text LF", text_options(LineEnd::Lf), Encoding::Text, LineEnd::Lf},
      {"binary", binary_options(), Encoding::Binary, LineEnd::Lf},
  };
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    const std::string bytes = write_string(doc, v.options);
    ASSERT_EQ(bytes.rfind(v.encoding == Encoding::Binary ? "BINARY\n" : "", 0), 0u);
    const Document back = read_clean(bytes);
    EXPECT_EQ(first_difference(doc, back), "");
    EXPECT_EQ(back.encoding, v.encoding);
    EXPECT_EQ(back.line_end, v.line_end);
    // A file the writer wrote comes back byte for byte.
    EXPECT_TRUE(write_string(back, v.options) == bytes) << "rewrite differs";
  }
}

TEST_P(Generated, TextToBinaryToTextIsIdentical) {
  const Document doc = GetParam().make();
  const std::string text = write_string(doc);
  const Document from_text = read_clean(text);
  const std::string binary = write_string(from_text, binary_options());
  EXPECT_NE(binary, text);
  const Document from_binary = read_clean(binary);
  EXPECT_EQ(first_difference(from_text, from_binary), "");
  EXPECT_TRUE(write_string(from_binary) == text) << "text -> binary -> text changed the bytes";
}

TEST_P(Generated, PrecisionFourWritesFourDecimalsWithinHalfAUnit) {
  const Document doc = GetParam().make();
  const std::string text = write_string(doc, text_options(LineEnd::Lf, 4));
  // Every number with a point has exactly 4 decimals. Free-text fields (names,
  // file names, classes) are skipped: they may contain points.
  size_t numbers = 0;
  for (const std::string& raw : split_lines(text)) {
    const std::string line = strip_indent(raw);
    bool free_text = false;
    for (const char* tag : {"Name:", "Class:", "FN:", "Fi:", "Obj:", "UserProp:"})
      free_text = free_text || starts_with(line, tag);
    if (free_text) continue;
    size_t pos = 0;
    while (pos < line.size()) {
      size_t end = line.find_first_of(" \t", pos);
      if (end == std::string::npos) end = line.size();
      const std::string token = line.substr(pos, end - pos);
      pos = end + 1;
      const size_t dot = token.find('.');
      if (dot == std::string::npos) continue;
      ++numbers;
      ASSERT_EQ(token.size() - dot - 1, 4u) << "'" << token << "' in: " << line;
      ASSERT_EQ(token.find_first_not_of("-0123456789."), std::string::npos) << token;
    }
  }
  size_t floats = 0;
  visit_floats(doc, [&](const float&) { ++floats; });
  EXPECT_EQ(numbers, floats);

  // Reading back: each float within 0.5e-4 of the original (the decimal
  // rounding) plus half a float spacing (the nearest float to that decimal);
  // everything else identical.
  const Document back = read_clean(text);
  std::vector<float> read;
  visit_floats(back, [&](const float& f) { read.push_back(f); });
  ASSERT_EQ(read.size(), floats);
  Document patched = doc;
  size_t i = 0, changed = 0;
  visit_floats(patched, [&](float& f) {
    const float r = read[i++];
    const double spacing = std::nextafter(std::fabs(r), INFINITY) - std::fabs(r);
    EXPECT_LE(std::fabs(double(f) - double(r)), 5e-5 + spacing / 2) << f << " came back as " << r;
    changed += f != r;
    f = r;
  });
  EXPECT_EQ(first_difference(patched, back), "");
  // Generated values have more than 4 decimals, so rounding changed some.
  EXPECT_GT(changed, 0u);
}

// ---- properties the generators promise ---------------------------------------

TEST(Generators, LargeMeshHasTwoUvLayersWithDifferentSeams) {
  const Document doc = make_large_mesh(10000, 5);
  EXPECT_GE(doc.triangle_count(), 10000u);
  EXPECT_LT(doc.triangle_count(), 10000u + 2 * 101); // the smallest grid: at most one extra row
  ASSERT_EQ(doc.materials.size(), 1u);
  const Material& multi = doc.materials[0];
  ASSERT_TRUE(multi.is_multi());
  ASSERT_GE(multi.sub_materials->size(), 2u);
  for (const Material& sub : *multi.sub_materials) {
    EXPECT_EQ(sub.primary.flag, Flag::Yes);
    EXPECT_EQ(sub.secondary.flag, Flag::Yes);
    EXPECT_EQ(sub.secondary.texture.channel, 5);
  }
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.material_id, 0);
  EXPECT_GE(o.groups.size(), 4u);
  // A seam of a layer: one position index used with two texture indices.
  std::vector<std::vector<uint32_t>> uv_of_vertex[2];
  uv_of_vertex[0].resize(o.positions.size());
  uv_of_vertex[1].resize(o.positions.size());
  std::vector<bool> seam[2] = {std::vector<bool>(o.positions.size()), std::vector<bool>(o.positions.size())};
  bool zero_mask = false, multi_bit_mask = false, group_ids_repeat = false;
  for (size_t g = 0; g < o.groups.size(); ++g) {
    const Group& grp = o.groups[g];
    EXPECT_EQ(grp.tex_stream_count(), 2);
    EXPECT_LT(grp.id, static_cast<int>(multi.sub_materials->size()));
    for (size_t h = 0; h < g; ++h)
      group_ids_repeat = group_ids_repeat || o.groups[h].id == grp.id;
    for (size_t t = 0; t < grp.triangles.size(); ++t) {
      zero_mask = zero_mask || grp.triangles[t].smoothing == 0;
      multi_bit_mask = multi_bit_mask || (grp.triangles[t].smoothing & (grp.triangles[t].smoothing - 1)) != 0;
      for (int layer = 0; layer < 2; ++layer)
        for (int k = 0; k < 3; ++k) {
          auto& seen = uv_of_vertex[layer][grp.triangles[t].v[k]];
          const uint32_t uv = grp.tex[layer][t][k];
          if (!seen.empty() && std::find(seen.begin(), seen.end(), uv) == seen.end())
            seam[layer][grp.triangles[t].v[k]] = true;
          if (std::find(seen.begin(), seen.end(), uv) == seen.end()) seen.push_back(uv);
        }
    }
  }
  EXPECT_TRUE(zero_mask);
  EXPECT_TRUE(multi_bit_mask);
  EXPECT_TRUE(group_ids_repeat);
  size_t only0 = 0, only1 = 0;
  for (size_t v = 0; v < o.positions.size(); ++v) {
    only0 += seam[0][v] && !seam[1][v];
    only1 += seam[1][v] && !seam[0][v];
  }
  EXPECT_GT(only0, 0u) << "layer 0 has no seam of its own";
  EXPECT_GT(only1, 0u) << "layer 1 has no seam of its own";
  EXPECT_GT(o.tex_coords.size(), o.positions.size());
}

TEST(Generators, CharacterHasEveryTrackKindAndTransforms) {
  const Document doc = make_character_all_tracks(3);
  EXPECT_EQ(doc.header, Header::Character);
  EXPECT_EQ(doc.animation_mode, AnimationMode::Keyframe);
  bool kinds[8] = {};
  bool no_anim = false, has_parent = false;
  for (const Object& o : doc.objects) {
    EXPECT_TRUE(o.pivot && o.mirror && o.transform) << o.name;
    has_parent = has_parent || o.parent >= 0;
    no_anim = no_anim || o.anim_ctrl == Flag::No;
    for (const Track& t : o.tracks) {
      kinds[static_cast<int>(t.kind)] = true;
      EXPECT_GE(t.key_count(), 3u);
    }
  }
  for (int k = 0; k < 8; ++k)
    EXPECT_TRUE(kinds[k]) << track_tag(static_cast<TrackKind>(k));
  EXPECT_TRUE(no_anim);
  EXPECT_TRUE(has_parent);
}

int nesting_depth(const Material& m) {
  if (!m.is_multi()) return 0;
  int d = 0;
  for (const Material& s : *m.sub_materials)
    d = std::max(d, nesting_depth(s));
  return d + 1;
}

size_t leaf_count(const Material& m) {
  if (!m.is_multi()) return m.primary.flag == Flag::Yes && m.secondary.flag == Flag::Yes ? 1 : 0;
  size_t n = 0;
  for (const Material& s : *m.sub_materials)
    n += leaf_count(s);
  return n;
}

TEST(Generators, NestedMultimaterialHasTheAskedShape) {
  const Document doc = make_nested_multimaterial(3, 4);
  EXPECT_EQ(nesting_depth(doc.materials[0]), 3);
  EXPECT_EQ(leaf_count(doc.materials[0]), 64u); // 4^3 textured leaves
  ASSERT_EQ(doc.objects[0].groups.size(), 4u);
  for (int g = 0; g < 4; ++g)
    EXPECT_EQ(doc.objects[0].groups[g].id, g);
  EXPECT_EQ(nesting_depth(make_nested_multimaterial(64, 1).materials[0]), 64);
}

TEST(Generators, FullAnimationMovesEveryVertexInEveryFrame) {
  const Document doc = make_full_animation(4, 10, 1);
  EXPECT_EQ(doc.animation_mode, AnimationMode::Full);
  EXPECT_EQ(doc.frame_count, 4);
  EXPECT_EQ(doc.frame_labels, (std::vector<int32_t>{0, 1, 2, 3}));
  for (const Object& o : doc.objects) {
    ASSERT_EQ(o.frame_positions.size(), 3u);
    const std::vector<Vec3>* prev = &o.positions;
    for (const std::vector<Vec3>& f : o.frame_positions) {
      ASSERT_EQ(f.size(), o.positions.size());
      for (size_t v = 0; v < f.size(); ++v)
        EXPECT_FALSE(f[v].y == (*prev)[v].y && f[v].z == (*prev)[v].z) << o.name << " vertex " << v;
      prev = &f;
    }
  }
  EXPECT_EQ(doc.objects[0].positions.size(), 10u);
  EXPECT_EQ(doc.objects[0].triangle_count(), 8u);
}

TEST(Generators, SeedsChangeTheValues) {
  EXPECT_NE(first_difference(make_large_mesh(500, 1), make_large_mesh(500, 2)), "");
  EXPECT_NE(first_difference(make_character_all_tracks(1), make_character_all_tracks(2)), "");
  EXPECT_NE(first_difference(make_full_animation(3, 9, 1), make_full_animation(3, 9, 2)), "");
}

// ---- layout variations of the same text ----------------------------------------

/// The character (materials with both texture kinds, Piv/TM, every track
/// kind), written with LF, as the base text the variations change.
const Document& base_doc() {
  static const Document doc = make_character_all_tracks(11);
  return doc;
}
const std::string& base_text() {
  static const std::string text = write_string(base_doc(), text_options(LineEnd::Lf));
  return text;
}

TEST(Layout, LineEndStylesReadTheSame) {
  const std::string lf = base_text();
  const std::string crlf = replace_all(lf, "\n", "\r\n");
  const std::string cr = replace_all(lf, "\n", "\r");
  // The writer's CR LF and CR outputs are the LF text with other line ends.
  EXPECT_TRUE(write_string(base_doc(), text_options(LineEnd::CrLf)) == crlf);
  EXPECT_TRUE(write_string(base_doc(), text_options(LineEnd::Cr)) == cr);
  const Document a = read_clean(lf), b = read_clean(crlf), c = read_clean(cr);
  EXPECT_EQ(first_difference(base_doc(), a), "");
  EXPECT_EQ(first_difference(a, b), "");
  EXPECT_EQ(first_difference(a, c), "");
  EXPECT_EQ(a.line_end, LineEnd::Lf);
  EXPECT_EQ(b.line_end, LineEnd::CrLf);
  EXPECT_EQ(c.line_end, LineEnd::Cr);
  // Mixed line ends in one file read the same too.
  std::vector<std::string> lines = split_lines(lf);
  std::string mixed;
  for (size_t i = 0; i < lines.size(); ++i)
    mixed += lines[i] + (i % 3 == 0 ? "\r\n" : i % 3 == 1 ? "\n" : "\r");
  EXPECT_EQ(first_difference(a, read_clean(mixed)), "");
}

TEST(Layout, LineEndStylesReadTheSameForTheLargeMesh) {
  const Document doc = make_large_mesh(3000, 4);
  const std::string lf = write_string(doc, text_options(LineEnd::Lf));
  for (const char* eol : {"\r\n", "\r"})
    EXPECT_EQ(first_difference(doc, read_clean(replace_all(lf, "\n", eol))), "") << (eol[1] ? "CR LF" : "CR");
}

TEST(Layout, TabsAndSpacesAreInterchangeable) {
  // Indentation as spaces, separators as tabs or runs of blanks. Free-text
  // fields keep their inner spaces (they are part of the value) but may have
  // any blanks after the tag.
  std::vector<std::string> out;
  for (const std::string& raw : split_lines(base_text())) {
    const std::string indent(2 * (raw.size() - strip_indent(raw).size()), ' ');
    std::string line = strip_indent(raw);
    bool free_text = false;
    for (const char* tag : {"Name:", "Class:", "FN:", "Fi:", "Obj:", "UserProp:"})
      free_text = free_text || starts_with(line, tag);
    if (starts_with(line, "Sh: ") && !(line[4] >= '0' && line[4] <= '9')) free_text = true;
    if (free_text) {
      const size_t sp = line.find(' ');
      if (sp != std::string::npos) line.replace(sp, 1, "\t \t");
    } else {
      line = replace_all(line, " ", " \t");
    }
    out.push_back(indent + line + " \t"); // trailing blanks too
  }
  const std::string text = join_lines(out);
  ASSERT_NE(text, base_text());
  EXPECT_EQ(first_difference(base_doc(), read_clean(text)), "");
  // And the other way: no indentation at all, single tabs as separators.
  std::string tabs;
  for (const std::string& raw : split_lines(base_text())) {
    std::string line = strip_indent(raw);
    if (!starts_with(line, "Name:") && !starts_with(line, "Obj:") && !starts_with(line, "Class:") &&
        !starts_with(line, "UserProp:") && !starts_with(line, "FN:"))
      line = replace_all(line, " ", "\t");
    tabs += line + "\n";
  }
  EXPECT_EQ(first_difference(base_doc(), read_clean(tabs)), "");
}

TEST(Layout, SpacedTagSpellingsReadTheSame) {
  std::string text = base_text();
  text = replace_all(text, "TV_List:", "TV List:");
  text = replace_all(text, "\tV_List:", "\tV List:");
  text = replace_all(text, "I_List:", "I List:");
  text = replace_all(text, "Anim_Ctrl:", "Anim Ctrl:");
  text = replace_all(text, "Animation_mode:", "Animation mode:");
  for (const char* tag : {"V_List:", "TV_List:", "I_List:", "Anim_Ctrl:", "Animation_mode:"})
    ASSERT_EQ(text.find(tag), std::string::npos) << tag;
  EXPECT_EQ(first_difference(base_doc(), read_clean(text)), "");
  // Any blanks between the two words.
  EXPECT_EQ(first_difference(base_doc(), read_clean(replace_all(text, "V List:", "V \t List:"))), "");
}

TEST(Layout, NumbersMayWrapOverLines) {
  std::vector<std::string> lines = split_lines(base_text());
  // A vertex over 3 lines (the first vertex of the first object).
  const size_t v = find_line(lines, "V_List:") + 1;
  lines[v] = replace_all(lines[v], " ", "\n\t\t");
  // Piv: over 2 lines (after its third value), of the second object.
  const size_t piv = find_line(lines, "Piv:", 1);
  {
    size_t pos = 0;
    for (int k = 0; k < 4; ++k)
      pos = lines[piv].find(' ', pos + 1);
    lines[piv].replace(pos, 1, "\n\t");
  }
  // TM: one value per line; a track key over 2 lines; a triangle over 2 lines.
  const size_t tm = find_line(lines, "TM:");
  lines[tm] = replace_all(lines[tm], " ", "\n");
  const size_t key = find_line(lines, "PsBez:") + 1;
  lines[key] = replace_all(lines[key], " ", "\n\t\t\t");
  const size_t tri = find_line(lines, "I:");
  lines[tri].replace(lines[tri].rfind(' '), 1, "\n");
  const std::string text = join_lines(lines);
  EXPECT_EQ(split_lines(text).size(), lines.size() + 2 + 1 + 15 + 10 + 1); // every break counted
  EXPECT_EQ(first_difference(base_doc(), read_clean(text)), "");
}

// ---- braces ------------------------------------------------------------------------

struct Located {
  uint32_t line, column;
};

/// Line and column (from 1) of the first non-blank byte at or after line
/// `index` (from 0) of `lines`: where the reader finds the next token.
Located next_token(const std::vector<std::string>& lines, size_t index) {
  for (size_t i = index; i < lines.size(); ++i) {
    const size_t col = lines[i].find_first_not_of(" \t");
    if (col != std::string::npos) return {static_cast<uint32_t>(i + 1), static_cast<uint32_t>(col + 1)};
  }
  return {static_cast<uint32_t>(lines.size() + 1), 1};
}

/// Reads `text`, expecting the document of `expected` with exactly one warning
/// at `at`; then reads it in strict mode, expecting exactly one error there.
void expect_one_warning(const std::string& text, const Document& expected, Located at,
                        const std::string& found_gist) {
  ReadResult r = read_memory(text);
  ASSERT_TRUE(r.ok()) << r.error()->format();
  ASSERT_EQ(r.diagnostics.size(), 1u) << all_diagnostics(r);
  const Diagnostic& w = r.diagnostics[0];
  EXPECT_EQ(w.severity, Severity::Warning);
  EXPECT_EQ(w.line, at.line) << w.format();
  EXPECT_EQ(w.column, at.column) << w.format();
  EXPECT_NE((w.expected + " " + w.found).find(found_gist), std::string::npos) << w.format();
  EXPECT_EQ(first_difference(expected, *r.document), "");

  ReadOptions strict;
  strict.strict = true;
  ReadResult s = read_memory(text, strict);
  EXPECT_FALSE(s.ok());
  ASSERT_EQ(s.diagnostics.size(), 1u);
  EXPECT_EQ(s.diagnostics[0].severity, Severity::Error);
  EXPECT_EQ(s.diagnostics[0].line, at.line);
  EXPECT_EQ(s.diagnostics[0].column, at.column);
  EXPECT_NE(s.diagnostics[0].note.find("strict"), std::string::npos) << s.diagnostics[0].format();
}

struct BraceCase {
  const char* name;
  const char* after_prefix; ///< the brace line follows the nth line starting with this
  int nth;
  const char* brace; ///< "{" or "}"
  const char* gist;  ///< part of the warning's expected text
  /// Where the warning lands when not at the next token: the next line
  /// starting with this (Piv:, Mir: and TM: may come before an object's brace,
  /// so the brace is missed only at MatID:).
  const char* warn_at = nullptr;
};

TEST(Braces, AMissingLoneBraceIsAWarningAndTheDocumentIsTheSame) {
  const BraceCase cases[] = {
      {"material {", "Mat# 0", 0, "{", "{ opening the material"},
      {"texture block }", "Tx: Y", 0, "}", "} closing the texture block"},
      {"texture block {", "Tx: Y", 0, "{", "{ opening the texture block"},
      {"frame {", "Frame: 0", 0, "{", "{ opening the frame"},
      {"object {", "Par: -1", 0, "{", "{ opening the object", "MatID:"},
      {"object }", "ScBez:", 0, "}", "} closing the object"},
  };
  const std::vector<std::string> lines = split_lines(base_text());
  for (const BraceCase& c : cases) {
    SCOPED_TRACE(c.name);
    size_t at = find_line(lines, c.after_prefix, c.nth) + 1;
    // Closing braces come after the block's content: the first brace line at
    // or after `at` with that brace.
    while (at < lines.size() && strip_indent(lines[at]) != c.brace)
      ++at;
    ASSERT_LT(at, lines.size());
    std::vector<std::string> edited = lines;
    edited.erase(edited.begin() + static_cast<long>(at));
    const size_t warn_line = c.warn_at ? find_line(edited, c.warn_at) : at;
    ASSERT_GE(warn_line, at);
    expect_one_warning(join_lines(edited), base_doc(), next_token(edited, warn_line), c.gist);
  }
}

TEST(Braces, MissingClosingBracesAtTheEndOfEachBlock) {
  std::vector<std::string> lines = split_lines(base_text());
  // The material list's last "}" (before ENDMATERIALS) and the frame's "}"
  // (before ENDGEOMETRY).
  for (const char* next : {"ENDMATERIALS", "ENDGEOMETRY"}) {
    SCOPED_TRACE(next);
    const size_t end = find_line(lines, next);
    ASSERT_EQ(strip_indent(lines[end - 1]), "}");
    std::vector<std::string> edited = lines;
    edited.erase(edited.begin() + static_cast<long>(end - 1));
    expect_one_warning(join_lines(edited), base_doc(), next_token(edited, end - 1), "} closing");
  }
}

TEST(Braces, SubMaterialBracesMayBeMissing) {
  const Document doc = make_nested_multimaterial(2, 2);
  const std::vector<std::string> lines = split_lines(write_string(doc, text_options(LineEnd::Lf)));
  const size_t sub = find_line(lines, "Sub 1");
  ASSERT_EQ(strip_indent(lines[sub + 1]), "{");
  std::vector<std::string> edited = lines;
  edited.erase(edited.begin() + static_cast<long>(sub + 1));
  expect_one_warning(join_lines(edited), doc, next_token(edited, sub + 1), "{ opening the sub-material");
}

TEST(Braces, AStrayClosingBraceBeforeEndmaterialsIsAWarning) {
  std::vector<std::string> lines = split_lines(base_text());
  const size_t end = find_line(lines, "ENDMATERIALS");
  lines.insert(lines.begin() + static_cast<long>(end), "}");
  expect_one_warning(join_lines(lines), base_doc(), {static_cast<uint32_t>(end + 1), 1}, "stray }");
}

// AAM.md: "a missing or extra lone brace is reported as a warning, not an
// error". The reader tolerates an extra "}" only between materials; these
// extra braces elsewhere are errors today. Enable when the reader takes them.
TEST(Braces, AnExtraLoneBraceAnywhereIsAWarning) {
  const std::vector<std::string> lines = split_lines(base_text());
  struct Extra {
    const char* before; ///< inserted before the first line starting with this
    const char* brace;
  };
  for (const Extra& e : {Extra{"ENDMATERIALS", "{"}, Extra{"Obj: 1", "}"}, Extra{"ENDGEOMETRY", "}"},
                         Extra{"NObj:", "}"}, Extra{"MATERIALS", "{"}}) {
    SCOPED_TRACE(std::string(e.brace) + " before " + e.before);
    std::vector<std::string> edited = lines;
    const size_t at = find_line(edited, e.before);
    edited.insert(edited.begin() + static_cast<long>(at), e.brace);
    expect_one_warning(join_lines(edited), base_doc(), {static_cast<uint32_t>(at + 1), 1}, e.brace);
  }
}

// ---- opaque lines -----------------------------------------------------------------

struct OpaqueCase {
  const char* name;
  const char* after_prefix; ///< inserted after the first line starting with this
  int nth;
  const char* indent; ///< the writer's indentation at that place
  const char* text;   ///< lines without indentation, \n-separated
};

TEST(Opaque, UnknownLinesAreKeptWarnedAndWrittenBackInPlace) {
  const OpaqueCase cases[] = {
      {"after the header", "AAM_CHARACTER", 0, "", "XVR_VERSION: 2"},
      {"in a material", "Di:", 0, "\t", "Custom: 1 2 3"},
      {"in the second texture block", "FN:", 1, "\t\t", "Crop: 0 0 1 1"},
      {"in an object, with numbers below", "MatID:", 1, "\t", "Weights: 2\n0.5 0.5\n1.0 0.0"},
      {"in an object, with a brace block", "UserProp:", 0, "\t", "Helper: Dummy\n{\nSize: 1\n}"},
      {"after ENDMATERIALS", "ENDMATERIALS", 0, "", "LIGHTS: 0"},
      {"after an object's tracks", "RtIPA:", 1, "\t", "Note: end"},
      {"after ENDGEOMETRY", "ENDGEOMETRY", 0, "", "EOF_MARKER"},
  };
  const std::vector<std::string> lines = split_lines(base_text());
  for (const OpaqueCase& c : cases) {
    SCOPED_TRACE(c.name);
    size_t at = find_line(lines, c.after_prefix, c.nth);
    if (std::string(c.after_prefix) == "RtIPA:") // after that track's keys
      while (at + 1 < lines.size() && strip_indent(lines[at + 1]) != "}")
        ++at;
    const std::string indent = c.indent;
    std::vector<std::string> edited = lines;
    std::vector<std::string> inserted = split_lines(std::string(c.text) + "\n");
    for (size_t k = 0; k < inserted.size(); ++k)
      edited.insert(edited.begin() + static_cast<long>(at + 1 + k), indent + inserted[k]);
    const std::string text = join_lines(edited);

    ReadResult r = read_memory(text);
    ASSERT_TRUE(r.ok()) << r.error()->format();
    ASSERT_EQ(r.diagnostics.size(), 1u);
    EXPECT_EQ(r.diagnostics[0].severity, Severity::Warning);
    EXPECT_EQ(r.diagnostics[0].line, at + 2);
    EXPECT_EQ(r.diagnostics[0].column, indent.size() + 1);
    const std::string first_word = inserted[0].substr(0, inserted[0].find(' '));
    EXPECT_NE(r.diagnostics[0].found.find(first_word), std::string::npos) << r.diagnostics[0].format();
    // Written back in place: the writer's output is the edited text itself.
    const std::string written = write_string(*r.document, text_options(LineEnd::Lf));
    EXPECT_TRUE(written == text) << written;
    EXPECT_NE(first_difference(base_doc(), *r.document), "");
    // In strict mode the same line is the one error.
    ReadOptions strict;
    strict.strict = true;
    ReadResult s = read_memory(text, strict);
    EXPECT_FALSE(s.ok());
    ASSERT_EQ(s.diagnostics.size(), 1u);
    EXPECT_EQ(s.diagnostics[0].line, at + 2);
  }
}

TEST(Opaque, ShadersBlockIsKeptAndWrittenBack) {
  std::vector<std::string> lines = split_lines(base_text());
  const size_t end = find_line(lines, "ENDMATERIALS");
  const std::vector<std::string> block = {"SHADERS", "NShaders: 1", "Shader: 0 water.fx", "{",
                                          "Pass: 2", "}",           "ENDSHADERS"};
  lines.insert(lines.begin() + static_cast<long>(end + 1), block.begin(), block.end());
  const std::string text = join_lines(lines);
  ReadResult r = read_memory(text);
  ASSERT_TRUE(r.ok()) << r.error()->format();
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].line, end + 2);
  EXPECT_EQ(r.diagnostics[0].column, 1u);
  EXPECT_NE(r.diagnostics[0].found.find("SHADERS"), std::string::npos);
  // The block is opaque data at the top level, line by line.
  size_t kept = 0;
  for (const ExtraLine& e : r.document->extras)
    kept += std::find(block.begin(), block.end(), e.text) != block.end();
  EXPECT_EQ(kept, block.size());
  EXPECT_TRUE(write_string(*r.document, text_options(LineEnd::Lf)) == text);
  // Also through the binary encoding.
  const Document back = read_memory(write_string(*r.document, binary_options())).document.value();
  EXPECT_EQ(first_difference(*r.document, back), "");

  ReadOptions strict;
  strict.strict = true;
  ReadResult s = read_memory(text, strict);
  EXPECT_FALSE(s.ok());
  ASSERT_EQ(s.diagnostics.size(), 1u);
  EXPECT_EQ(s.diagnostics[0].line, end + 2);
}

TEST(Opaque, ShadersBlockWithoutEndIsAnError) {
  std::vector<std::string> lines = split_lines(base_text());
  lines.push_back("SHADERS");
  lines.push_back("Shader: 0 water.fx");
  ReadResult r = read_memory(join_lines(lines));
  EXPECT_FALSE(r.ok());
  ASSERT_NE(r.error(), nullptr);
  EXPECT_NE(r.error()->expected.find("ENDSHADERS"), std::string::npos) << r.error()->format();
}

} // namespace
} // namespace aam
