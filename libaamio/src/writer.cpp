// AAM writer: Document -> text or binary AAM.
//
// The layout is canonical and copies the real exporters: tags in a fixed
// order (format.h slots), tab indentation, braces on their own lines, a
// blank line between objects. Opaque lines go back right after the field
// they followed. Since nothing depends on how the input was laid out,
// writing a document read from this writer's output gives the same bytes.
#include <aam/aamio.h>

#include "float_text.h"
#include "format.h"

#include <cassert>
#include <cstring>

namespace aam {

namespace detail {
namespace {

class Writer {
public:
  Writer(const Document& doc, const WriteOptions& options)
      : doc_(doc), binary_(options.encoding == Encoding::Binary), precision_(options.precision) {
    eol_ = binary_                           ? "\n"
           : options.line_end == LineEnd::Lf ? "\n"
           : options.line_end == LineEnd::Cr ? "\r"
                                             : "\r\n";
  }

  std::string run() {
    out_.reserve(estimate_size());
    if (binary_) line(0, kBinaryMarker);
    if (doc_.header != Header::None) line(0, header_tag(doc_.header));
    // An opaque line can begin with the bytes of a UTF-8 byte order mark (it
    // was not at the start of the file it came from). As the first bytes of
    // a text file the reader would skip them as a BOM and lose them, so such
    // a line is pushed down by an empty line, which the reader skips.
    if (out_.empty()) {
      for (const ExtraLine& e : doc_.extras)
        if (e.after == kDocHeader) {
          if (e.text.compare(0, 3, "\xEF\xBB\xBF") == 0) out_ += eol_;
          break;
        }
    }
    extras(doc_.extras, kDocHeader, 0);

    line(0, "MATERIALS");
    begin(0, "MatCount:");
    integer(static_cast<int64_t>(doc_.materials.size()));
    end();
    for (const Material& m : doc_.materials) {
      begin(0, "Mat#");
      integer(m.id);
      end();
      material_body(m, 0);
    }
    line(0, "ENDMATERIALS");
    extras(doc_.extras, kDocMaterials, 0);

    line(0, doc_.smoothing_groups_enabled ? "GEOMETRY SmGEnabled" : "GEOMETRY");
    extras(doc_.extras, kDocGeometryLine, 0);
    begin(0, "NObj:");
    integer(static_cast<int64_t>(doc_.objects.size()));
    end();
    extras(doc_.extras, kDocObjectCount, 0);
    begin(0, "NFrames:");
    integer(doc_.frame_count);
    end();
    extras(doc_.extras, kDocFrameCount, 0);
    begin(0, "Animation_mode:");
    text(animation_mode_name(doc_.animation_mode));
    end();
    extras(doc_.extras, kDocAnimationMode, 0);

    for (size_t f = 0; f < doc_.frame_labels.size(); ++f) {
      begin(0, "Frame:");
      integer(doc_.frame_labels[f]);
      end();
      line(0, "{");
      for (size_t i = 0; i < doc_.objects.size(); ++i) {
        if (i > 0) out_ += eol_;
        if (f == 0)
          object(doc_.objects[i]);
        else
          later_frame_object(doc_.objects[i], f - 1);
      }
      line(0, "}");
    }
    extras(doc_.extras, kDocFrames, 0);
    line(0, "ENDGEOMETRY");
    extras(doc_.extras, kDocEnd, 0);
    return std::move(out_);
  }

private:
  // ---- low-level output --------------------------------------------------

  void indent(int depth) { out_.append(static_cast<size_t>(depth), '\t'); }
  void line(int depth, std::string_view s) {
    indent(depth);
    out_ += s;
    out_ += eol_;
  }
  /// Starts "tag" at `depth`; values follow, each with a leading space.
  void begin(int depth, std::string_view tag) {
    indent(depth);
    out_ += tag;
  }
  void end() { out_ += eol_; }
  void text(std::string_view s) {
    out_ += ' ';
    out_ += s;
  }
  void integer(int64_t v) {
    char buf[24];
    out_ += ' ';
    out_.append(buf, format_int(buf, v));
  }
  void real(float v) {
    char buf[64];
    out_ += ' ';
    out_.append(buf, format_float(buf, v, precision_));
  }
  template <size_t N> void reals(const std::array<float, N>& v) {
    for (float f : v)
      real(f);
  }
  void color(const Color& c) {
    real(c.r);
    real(c.g);
    real(c.b);
  }
  void raw(const void* data, size_t bytes) { out_.append(static_cast<const char*>(data), bytes); }

  void extras(const std::vector<ExtraLine>& lines, uint32_t after, int depth) {
    for (const ExtraLine& e : lines)
      if (e.after == after) line(depth, e.text);
  }

  // ---- materials ---------------------------------------------------------

  void material_body(const Material& m, int depth) {
    const int d = depth + 1;
    line(depth, "{");
    extras(m.extras, 0, d);
    if (m.name) {
      begin(d, "Name:");
      text(*m.name);
      end();
    }
    extras(m.extras, kMatName, d);
    if (m.class_name) {
      begin(d, "Class:");
      text(*m.class_name);
      end();
    }
    extras(m.extras, kMatClass, d);
    if (m.sub_materials) {
      begin(d, "NSubs:");
      integer(static_cast<int64_t>(m.sub_materials->size()));
      end();
      for (const Material& sub : *m.sub_materials) {
        begin(d, "Sub");
        integer(sub.id);
        end();
        material_body(sub, d);
      }
    }
    extras(m.extras, kMatSubs, d);
    color_field(d, "Am:", m.ambient, m.extras, kMatAmbient);
    color_field(d, "Di:", m.diffuse, m.extras, kMatDiffuse);
    color_field(d, "Sp:", m.specular, m.extras, kMatSpecular);
    float_field(d, "Tr:", m.transparency, m.extras, kMatTransparency);
    float_field(d, "Sh:", m.shininess, m.extras, kMatShininess);
    float_field(d, "WS:", m.wire_size, m.extras, kMatWireSize);
    if (m.shading) {
      begin(d, "Sh:");
      text(*m.shading);
      end();
    }
    extras(m.extras, kMatShading, d);
    texture_slot(d, "Tx:", m.primary);
    extras(m.extras, kMatPrimary, d);
    texture_slot(d, "TS:", m.secondary);
    extras(m.extras, kMatSecondary, d);
    line(depth, "}");
  }

  void color_field(int d, std::string_view tag, const std::optional<Color>& v,
                   const std::vector<ExtraLine>& ex, uint32_t slot) {
    if (v) {
      begin(d, tag);
      color(*v);
      end();
    }
    extras(ex, slot, d);
  }
  void float_field(int d, std::string_view tag, const std::optional<float>& v,
                   const std::vector<ExtraLine>& ex, uint32_t slot) {
    if (v) {
      begin(d, tag);
      real(*v);
      end();
    }
    extras(ex, slot, d);
  }
  void string_field(int d, std::string_view tag, const std::optional<std::string>& v,
                    const std::vector<ExtraLine>& ex, uint32_t slot) {
    if (v) {
      begin(d, tag);
      text(*v);
      end();
    }
    extras(ex, slot, d);
  }

  void texture_slot(int d, std::string_view tag, const TextureSlot& slot) {
    if (slot.flag == Flag::Absent) return;
    begin(d, tag);
    text(slot.flag == Flag::Yes ? "Y" : "N");
    end();
    if (slot.flag != Flag::Yes) return;
    const Texture& t = slot.texture;
    const int e = d + 1;
    line(d, "{");
    extras(t.extras, 0, e);
    string_field(e, "FN:", t.file, t.extras, kTexFile);
    string_field(e, "Fi:", t.filtering, t.extras, kTexFiltering);
    if (t.channel) {
      begin(e, "Ch:");
      integer(*t.channel);
      end();
    }
    extras(t.extras, kTexChannel, e);
    float_field(e, "In:", t.intensity, t.extras, kTexIntensity);
    float_field(e, "UA:", t.u_angle, t.extras, kTexUAngle);
    float_field(e, "VA:", t.v_angle, t.extras, kTexVAngle);
    float_field(e, "WA:", t.w_angle, t.extras, kTexWAngle);
    float_field(e, "UO:", t.u_offset, t.extras, kTexUOffset);
    float_field(e, "VO:", t.v_offset, t.extras, kTexVOffset);
    float_field(e, "UT:", t.u_tiling, t.extras, kTexUTiling);
    float_field(e, "VT:", t.v_tiling, t.extras, kTexVTiling);
    line(d, "}");
  }

  // ---- objects -----------------------------------------------------------

  void object_head(const Object& o) {
    begin(1, "Obj:");
    integer(o.id);
    if (!o.name.empty()) text(o.name);
    end();
    begin(1, "Par:");
    integer(o.parent);
    end();
    line(1, "{");
  }

  void object(const Object& o) {
    const int d = 1;
    object_head(o);
    extras(o.extras, 0, d);
    if (o.pivot) {
      begin(d, "Piv:");
      reals(*o.pivot);
      end();
    }
    extras(o.extras, kObjPivot, d);
    if (o.mirror) {
      begin(d, "Mir:");
      integer(*o.mirror);
      end();
    }
    extras(o.extras, kObjMirror, d);
    if (o.transform) {
      begin(d, "TM:");
      reals(*o.transform);
      end();
    }
    extras(o.extras, kObjTransform, d);
    begin(d, "MatID:");
    integer(o.material_id);
    end();
    extras(o.extras, kObjMaterial, d);
    string_field(d, "UserProp:", o.user_prop, o.extras, kObjUserProp);
    positions(o.positions);
    extras(o.extras, kObjPositions, d);
    if (o.skin.flag != Flag::Absent) {
      begin(d, "SKIN:");
      text(o.skin.flag == Flag::Yes ? "Y" : "N");
      end();
      for (const std::string& s : o.skin.lines)
        line(d + 1, s);
    }
    extras(o.extras, kObjSkin, d);
    if (o.colors) {
      begin(d, "C_List:");
      integer(static_cast<int64_t>(o.colors->size()));
      float_list(reinterpret_cast<const float*>(o.colors->data()), o.colors->size(), 3);
    }
    extras(o.extras, kObjColors, d);
    begin(d, "TV_List:");
    integer(static_cast<int64_t>(o.tex_coords.size()));
    float_list(reinterpret_cast<const float*>(o.tex_coords.data()), o.tex_coords.size(), 2);
    extras(o.extras, kObjTexCoords, d);
    groups(o);
    extras(o.extras, kObjGroups, d);
    if (o.anim_ctrl != Flag::Absent) {
      begin(d, "Anim_Ctrl:");
      text(o.anim_ctrl == Flag::Yes ? "Y" : "N");
      end();
      for (const Track& t : o.tracks)
        track(t);
    }
    extras(o.extras, kObjAnimation, d);
    line(1, "}");
  }

  void later_frame_object(const Object& o, size_t frame) {
    object_head(o);
    begin(1, "MatID:");
    integer(o.material_id);
    end();
    positions(o.frame_positions[frame]);
    line(1, "}");
  }

  void positions(const std::vector<Vec3>& p) {
    begin(1, "V_List:");
    integer(static_cast<int64_t>(p.size()));
    float_list(reinterpret_cast<const float*>(p.data()), p.size(), 3);
  }

  /// The values of a list after its count: one line per item in text, raw
  /// float32 right after the count line's LF in binary.
  void float_list(const float* values, size_t items, int per_item) {
    end();
    if (binary_) {
      raw(values, items * static_cast<size_t>(per_item) * sizeof(float));
      return;
    }
    char buf[64];
    for (size_t i = 0; i < items; ++i) {
      out_ += "\t\t";
      for (int k = 0; k < per_item; ++k) {
        if (k) out_ += ' ';
        out_.append(buf, format_float(buf, values[i * per_item + k], precision_));
      }
      out_ += eol_;
    }
  }

  void groups(const Object& o) {
    begin(1, "I_List:");
    integer(static_cast<int64_t>(o.triangle_count()));
    integer(static_cast<int64_t>(o.groups.size()));
    end();
    char buf[24];
    for (const Group& g : o.groups) {
      begin(2, "NEWGROUP:");
      integer(g.id);
      end();
      const int streams = g.tex_stream_count();
      for (size_t i = 0; i < g.triangles.size(); ++i) {
        const Triangle& t = g.triangles[i];
        if (binary_) {
          raw(kBinaryTriangleTag.data(), kBinaryTriangleTag.size());
          raw(&t, kBinaryTriangleBytes);
          for (int s = 0; s < streams; ++s) {
            raw(kBinaryTexTag.data(), kBinaryTexTag.size());
            raw(g.tex[s][i].data(), kBinaryTexBytes);
          }
          continue;
        }
        out_ += "\t\tI:";
        for (uint32_t v : t.v) {
          out_ += ' ';
          out_.append(buf, format_int(buf, v));
        }
        out_ += ' ';
        out_.append(buf, format_int(buf, t.smoothing));
        out_ += eol_;
        for (int s = 0; s < streams; ++s) {
          out_ += "\t\tTI:";
          for (uint32_t v : g.tex[s][i]) {
            out_ += ' ';
            out_.append(buf, format_int(buf, v));
          }
          out_ += eol_;
        }
      }
      line(2, "ENDGROUP");
    }
  }

  void track(const Track& t) {
    begin(1, std::string(track_tag(t.kind)) + ":");
    integer(static_cast<int64_t>(t.key_count()));
    end();
    const size_t floats = static_cast<size_t>(track_floats_per_key(t.kind));
    for (size_t k = 0; k < t.key_count(); ++k) {
      indent(2);
      char buf[24];
      out_.append(buf, format_int(buf, t.frames[k]));
      for (size_t i = 0; i < floats; ++i)
        real(t.values[k * floats + i]);
      if (track_has_flag(t.kind)) integer(t.flags[k]);
      end();
    }
  }

  size_t estimate_size() const {
    // ~30 bytes per vertex line and triangle record in text, 12-36 in binary.
    size_t items = 0;
    for (const Object& o : doc_.objects) {
      items += o.positions.size() * (1 + o.frame_positions.size()) + o.tex_coords.size();
      for (const Group& g : o.groups)
        items += g.triangles.size() * (1 + static_cast<size_t>(g.tex_stream_count()));
    }
    return 4096 + items * (binary_ ? 20 : 32);
  }

  const Document& doc_;
  bool binary_;
  int precision_;
  const char* eol_;
  std::string out_;
};

} // namespace
} // namespace detail

std::string write_string(const Document& doc, const WriteOptions& options) {
  assert(check_document(doc).empty() && "write_string: the document breaks an invariant");
  assert(options.precision >= -1 && options.precision <= WriteOptions::kMaxPrecision);
  return detail::Writer(doc, options).run();
}

Status write_file(const Document& doc, const std::string& path, const WriteOptions& options) {
  if (options.precision < -1 || options.precision > WriteOptions::kMaxPrecision)
    return Status::invalid(path + ": cannot write: precision " + std::to_string(options.precision) +
                           " is outside -1.." + std::to_string(WriteOptions::kMaxPrecision));
  std::string problem = check_document(doc);
  if (!problem.empty()) return Status::invalid(path + ": cannot write: " + problem);
  return write_bytes_atomic(path, write_string(doc, options));
}

} // namespace aam
