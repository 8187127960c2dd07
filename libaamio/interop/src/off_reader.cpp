// OFF reader (see off_reader.h).
//
// One pass with a text cursor: the header keyword, the counts, then the
// vertex and face records. A record's values are read across any white
// space, up to those the header announces; the rest of its line is then
// skipped, since it holds what OFF leaves optional (colors of any length),
// which is how OpenMesh and MeshLab read OFF too. Failures are thrown as
// ReadFailure inside and come back from read_off as a Status.
#include "off_reader.h"

#include <string>
#include <vector>

namespace aam::interop {
namespace {

using detail::MeshData;
using detail::ReadFailure;

std::string vertex_name(uint64_t i) {
  return "vertex " + std::to_string(i);
}

class OffReader {
public:
  OffReader(std::string_view bytes, const std::string& file, detail::FaceRule& rule)
      : bytes_(bytes), file_(file), n_(bytes, 0, true, file), c_(n_.cursor()), rule_(rule) {}

  void run(MeshData& mesh, MeshReadStats& stats) {
    read_header();
    read_counts();
    read_vertices(mesh);
    read_faces(mesh, stats);
    n_.expect_end(
        faces_ ? "the end of the file after face " + std::to_string(faces_ - 1) +
                     " (the header's counts are used up)"
               : std::string("the end of the file after the vertices (the header's counts are used up)"));
    if (mesh.triangles.empty()) {
      throw ReadFailure{Status::Code::InvalidInput, file_ + ": no faces: the header says " +
                                                        std::to_string(vertices_) + " vertices and " +
                                                        std::to_string(faces_) + " faces" +
                                                        detail::skipped_note(stats)};
    }
  }

private:
  [[noreturn]] void unsupported(const char* at, const std::string& expected, const std::string& why) const {
    throw ReadFailure{Status::Code::Unsupported, detail::text_position(file_, bytes_, c_.offset_of(at)) +
                                                     "expected " + expected + ", found " +
                                                     detail::describe_at(at, c_.end()) + " (" + why + ")"};
  }

  /// `[ST][C][N][4][n]OFF [BINARY]`, after any blank and comment lines.
  void read_header() {
    c_.skip_space();
    const char* at = c_.pos();
    const std::string_view word = c_.token();
    size_t i = 0;
    auto take = [&](std::string_view prefix) {
      if (word.substr(i, prefix.size()) != prefix) return false;
      i += prefix.size();
      return true;
    };
    st_ = take("ST");
    color_ = take("C");
    normals_ = take("N");
    const bool four = take("4");
    const bool dimension = take("n");
    if (word.substr(i) != "OFF") n_.fail_at(at, "an OFF header ([ST][C][N]OFF)");
    if (four) unsupported(at, "[ST][C][N]OFF", "4OFF, homogeneous coordinates, is not supported");
    if (dimension)
      unsupported(at, "[ST][C][N]OFF", "nOFF, a vertex dimension other than 3, is not supported");
    c_.advance(word.size());
    if (!c_.at_line_end() && c_.token() == "BINARY")
      unsupported(c_.pos(), "ASCII OFF", "binary OFF is not supported; convert the file to ASCII OFF or PLY");
  }

  uint64_t count(const char* what, const char** at) {
    c_.skip_space();
    *at = c_.pos();
    const int64_t n = n_.integer([&] { return std::string(what); });
    if (n < 0) n_.fail_value(std::string(what) + " (0 or more)");
    return static_cast<uint64_t>(n);
  }

  /// `vertices faces [edges]`, on the header's line or a later one, checked
  /// against the bytes that follow: a vertex needs at least its numbers and
  /// a face its corner count, two bytes each (a token and a separator).
  void read_counts() {
    const char* vertices_at = nullptr;
    const char* faces_at = nullptr;
    const char* edges_at = nullptr;
    vertices_ = count("the vertex count", &vertices_at);
    faces_ = count("the face count", &faces_at);
    if (!c_.at_line_end()) count("the edge count (or the end of the counts line)", &edges_at);
    if (!c_.at_line_end()) n_.fail_at(c_.pos(), "the end of the counts line (vertices faces [edges])");

    if (vertices_ > detail::kMaxVertices) n_.fail_at(vertices_at, detail::kMaxVerticesText);
    const uint64_t per_vertex = 3 + (normals_ ? 3 : 0) + (st_ ? 2 : 0);
    const uint64_t left = c_.remaining();
    uint64_t numbers = left / 2;
    if (vertices_ > numbers / per_vertex)
      n_.fail_at(vertices_at, detail::count_expectation("vertex", numbers / per_vertex,
                                                        std::to_string(per_vertex) +
                                                            " numbers each, 2 bytes per number at least",
                                                        left));
    numbers -= vertices_ * per_vertex;
    if (faces_ > numbers)
      n_.fail_at(faces_at, detail::count_expectation(
                               "face", numbers, "1 number each at least, 2 bytes per number", numbers * 2));
  }

  void read_vertices(MeshData& mesh) {
    mesh.positions.reserve(vertices_); // read_counts bounded it by the bytes
    mesh.has_uv = st_;
    if (st_) mesh.uvs.reserve(vertices_);
    for (uint64_t i = 0; i < vertices_; ++i) {
      Vec3 p;
      p.x = n_.finite([&] { return "the x coordinate of " + vertex_name(i); });
      p.y = n_.finite([&] { return "the y coordinate of " + vertex_name(i); });
      p.z = n_.finite([&] { return "the z coordinate of " + vertex_name(i); });
      if (normals_)
        for (int k = 0; k < 3; ++k)
          n_.real([&] { return "the normal of " + vertex_name(i); });
      if (st_) {
        if (color_) skip_color(i);
        Vec2 uv;
        uv.x = n_.finite([&] { return "the s texture coordinate of " + vertex_name(i); });
        uv.y = n_.finite([&] { return "the t texture coordinate of " + vertex_name(i); });
        mesh.uvs.push_back(uv);
      }
      mesh.positions.push_back(p);
      c_.skip_line();
    }
  }

  /// With both `C` and `ST`, a color of 1, 3 or 4 numbers comes before the
  /// texture coordinates: all but the last two numbers of the line.
  void skip_color(uint64_t i) {
    const char* start = c_.pos();
    uint64_t tokens = 0;
    while (!c_.at_line_end()) {
      c_.advance(c_.token().size());
      ++tokens;
    }
    if (tokens < 2)
      n_.fail_at(c_.pos(), "the texture coordinates (s t) of " + vertex_name(i) + " at the end of its line");
    c_.set_pos(start);
    for (uint64_t k = 0; k + 2 < tokens; ++k)
      n_.real([&] { return "the color of " + vertex_name(i); });
  }

  void read_faces(MeshData& mesh, MeshReadStats& stats) {
    mesh.reserve_triangles(faces_); // read_counts bounded it by the bytes
    std::vector<uint32_t> corners;  // of the current face; length() bounds its size by the bytes
    for (uint64_t i = 0; i < faces_; ++i) {
      const uint64_t n = n_.length([&] { return "the corner count of face " + std::to_string(i); });
      ++stats.faces;
      bool valid = true;
      if (n < 3) {
        rule_.invalid([&] {
          return n_.message_value("3 or more corners for face " + std::to_string(i) +
                                  " (a face has at least 3)");
        });
        valid = false;
      }
      corners.clear();
      for (uint64_t k = 0; k < n; ++k) {
        auto what = [&] { return "corner " + std::to_string(k) + " of face " + std::to_string(i); };
        uint32_t v = 0;
        if (!valid) {
          // The face is already dropped: later indices must still be
          // integers, but are not judged (one face, one count).
          n_.integer([&] { return "a vertex index for " + what(); });
        } else if (n_.index(vertices_, rule_, what, &v)) {
          corners.push_back(v);
        } else {
          valid = false;
        }
      }
      if (valid) mesh.add_fan(corners, stats);
      c_.skip_line();
    }
  }

  std::string_view bytes_;
  const std::string& file_;
  detail::TextNumbers n_;
  detail::TextCursor& c_;
  detail::FaceRule& rule_;
  bool st_ = false, color_ = false, normals_ = false;
  uint64_t vertices_ = 0, faces_ = 0;
};

} // namespace

Status read_off(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats, const MeshReadOptions& options) {
  return detail::run_reader(file_name, [&] {
    MeshData mesh;
    MeshReadStats counts;
    detail::FaceRule rule(options, counts);
    OffReader(bytes, file_name, rule).run(mesh, counts);
    *doc = detail::make_document(std::move(mesh), object_name);
    if (stats) *stats = counts;
  });
}

} // namespace aam::interop
