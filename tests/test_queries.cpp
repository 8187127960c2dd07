// Document queries (aam/queries.h) and texture lookup (find_texture): the
// one box and diagonal rule, UV layers per stream, counts, and the texture
// references with the positions the reader recorded.
#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

// Line numbers are part of the test: FN: of Sub 0 Tx is on line 14, FN: of
// Sub 1 TS on line 27 (counted by hand, from 1). The second material is not
// multi and has a texture without FN: (not a reference).
const char* const kTextured = "MATERIALS\n"                     // 1
                              "MatCount: 2\n"                   // 2
                              "Mat# 0\n"                        // 3
                              "{\n"                             // 4
                              "\tName: multi\n"                 // 5
                              "\tClass: Multi\n"                // 6
                              "\tNSubs: 2\n"                    // 7
                              "\tSub 0\n"                       // 8
                              "\t{\n"                           // 9
                              "\t\tName: a\n"                   // 10
                              "\t\tClass: Standard\n"           // 11
                              "\t\tTx: Y\n"                     // 12
                              "\t\t{\n"                         // 13
                              "\t\t\tFN: wood.png\n"            // 14
                              "\t\t}\n"                         // 15
                              "\t\tTS: N\n"                     // 16
                              "\t}\n"                           // 17
                              "\tSub 1\n"                       // 18
                              "\t{\n"                           // 19
                              "\t\tName: b\n"                   // 20
                              "\t\tClass: Standard\n"           // 21
                              "\t\tTx: N\n"                     // 22
                              "\t\tTS: Y\n"                     // 23
                              "\t\t{\n"                         // 24
                              "\t\t\tCh: 5\n"                   // 25
                              "\t\t\tFi: PYRAMIDAL\n"           // 26
                              "  \t\tFN: maps\\Light Map.JPG\n" // 27 (FN: at column 5)
                              "\t\t}\n"                         // 28
                              "\t}\n"                           // 29
                              "}\n"                             // 30
                              "Mat# 1\n"                        // 31
                              "{\n"
                              "\tName: plain\n"
                              "\tClass: Standard\n"
                              "\tTx: Y\n"
                              "\t{\n"
                              "\t\tIn: 1\n"
                              "\t}\n"
                              "\tTS: N\n"
                              "}\n"
                              "ENDMATERIALS\n"
                              "GEOMETRY SmGEnabled\n"
                              "NObj: 1\n"
                              "NFrames: 1\n"
                              "Animation_mode: None\n"
                              "Frame: 0\n"
                              "{\n"
                              "\tObj: 0 Box\n"
                              "\tPar: -1\n"
                              "\t{\n"
                              "\tMatID: 0\n"
                              "\tV_List: 4\n"
                              "\t\t0 0 0\n"
                              "\t\t2 0 0\n"
                              "\t\t0 3 0\n"
                              "\t\t0 0 -6\n" // unused by any triangle, still in the box
                              "\tTV_List: 3\n"
                              "\t\t0 0\n"
                              "\t\t1 0\n"
                              "\t\t0 1\n"
                              "\tI_List: 2 2\n"
                              "\t\tNEWGROUP: 0\n"
                              "\t\tI: 0 1 2 1\n"
                              "\t\tTI: 0 1 2\n"
                              "\t\tENDGROUP\n"
                              "\t\tNEWGROUP: 1\n"
                              "\t\tI: 0 2 1 1\n"
                              "\t\tTI: 0 2 1\n"
                              "\t\tENDGROUP\n"
                              "\t}\n"
                              "}\n"
                              "ENDGEOMETRY\n";

aam::Document read(const std::string& text) {
  aam::ReadResult r = aam::read_memory(text);
  EXPECT_TRUE(r.ok()) << (r.error() ? r.error()->format() : "");
  return r.ok() ? std::move(*r.document) : aam::Document{};
}

TEST(Queries, TextureReferencesCarryTheFnPositionTheReaderSaw) {
  const aam::Document doc = read(kTextured);
  const std::vector<aam::TextureRef> refs = aam::texture_references(doc);
  ASSERT_EQ(refs.size(), 2u) << "a texture block without FN: names no file";
  EXPECT_EQ(refs[0].file, "wood.png");
  EXPECT_EQ(refs[0].material, "Mat# 0 Sub 0");
  EXPECT_EQ(refs[0].layer, 0);
  EXPECT_EQ(refs[0].position.line, 14u);
  EXPECT_EQ(refs[0].position.column, 4u); // after three tabs
  EXPECT_EQ(refs[1].file, "maps\\Light Map.JPG");
  EXPECT_EQ(refs[1].material, "Mat# 0 Sub 1");
  EXPECT_EQ(refs[1].layer, 1);
  EXPECT_EQ(refs[1].position.line, 27u);
  EXPECT_EQ(refs[1].position.column, 5u); // two spaces and two tabs before it
  // The offset is the byte of the F.
  EXPECT_EQ(std::string(kTextured).compare(refs[1].position.offset, 3, "FN:"), 0);
  // The same positions in CR LF and in binary encoding (lines by LF).
  std::string crlf;
  for (const char* p = kTextured; *p; ++p) {
    if (*p == '\n') crlf += '\r';
    crlf += *p;
  }
  const aam::Document dos = read(crlf);
  EXPECT_EQ(aam::texture_references(dos)[1].position.line, 27u);
  aam::WriteOptions binary{aam::Encoding::Binary};
  const aam::Document bin = read(aam::write_string(doc, binary));
  // The writer's canonical layout puts FN: first in its block: Sub 1's TS
  // block starts with FN: at line 25 of the binary file (counted by the
  // same rule on its own text).
  const std::string bytes = aam::write_string(doc, binary);
  const size_t fn = bytes.find("FN: maps");
  ASSERT_NE(fn, std::string::npos);
  const uint32_t line = 1 + static_cast<uint32_t>(std::count(bytes.begin(), bytes.begin() + fn, '\n'));
  EXPECT_EQ(aam::texture_references(bin)[1].position.line, line);
  // Documents compare equal whatever the positions hold.
  aam::Document moved = doc;
  (*moved.materials[0].sub_materials)[0].primary.texture.file_position = {};
  EXPECT_EQ(moved, doc);
}

TEST(Queries, OneBoxAndOneDiagonalRule) {
  aam::Document doc = read(kTextured);
  // Every V_List entry, used or not: x 0..2, y 0..3, z -6..0.
  const aam::Box box = aam::document_box(doc);
  ASSERT_FALSE(box.empty);
  EXPECT_EQ(box.min.z, -6.0f);
  EXPECT_EQ(box.max.y, 3.0f);
  EXPECT_DOUBLE_EQ(aam::document_diagonal(doc), 7.0); // sqrt(4 + 9 + 36)
  EXPECT_DOUBLE_EQ(aam::object_box(doc.objects[0]).diagonal(), 7.0);
  // Later Full frames count too (the object box is frame 0 only).
  doc.animation_mode = aam::AnimationMode::Full;
  doc.frame_labels = {0, 1};
  doc.objects[0].frame_positions = {doc.objects[0].positions};
  doc.objects[0].frame_positions[0][1] = {14, 0, 0};
  EXPECT_DOUBLE_EQ(aam::document_diagonal(doc), std::sqrt(14.0 * 14 + 9 + 36));
  EXPECT_DOUBLE_EQ(aam::object_box(doc.objects[0]).diagonal(), 7.0);
  EXPECT_EQ(aam::document_diagonal(aam::Document{}), 0.0);
}

TEST(Queries, StreamLayersFollowTheGroupsSubMaterial) {
  const aam::Document doc = read(kTextured);
  const aam::Object& o = doc.objects[0];
  // Group 0 -> Sub 0 (Tx only): its one stream is layer 0. Group 1 -> Sub 1
  // (Tx: N, TS: Y): its one stream is the lighting map, layer 1.
  EXPECT_EQ(aam::stream_layers(doc, o, o.groups[0]), (std::array<int, 2>{0, -1}));
  EXPECT_EQ(aam::stream_layers(doc, o, o.groups[1]), (std::array<int, 2>{1, -1}));
  EXPECT_EQ(aam::layer_stream(doc, o, o.groups[0], 0), 0);
  EXPECT_EQ(aam::layer_stream(doc, o, o.groups[0], 1), -1);
  EXPECT_EQ(aam::layer_stream(doc, o, o.groups[1], 1), 0);
  EXPECT_EQ(aam::uv_layers_used(doc), (std::array<bool, 2>{true, true}));
  EXPECT_EQ(aam::texture_vertex_count(doc), 3u);
  EXPECT_EQ(aam::material_count(doc), 4u); // 2 materials + 2 sub-materials
  EXPECT_EQ(aam::sub_material_count(doc), 2u);
}

TEST(Queries, FindTextureIgnoresCaseAndWindowsDirectories) {
  const fs::path dir = fs::temp_directory_path() / ("aam-queries-" + std::to_string(::getpid()));
  fs::create_directories(dir / "Maps");
  std::ofstream(dir / "wood.png") << "x";
  std::ofstream(dir / "Maps" / "light map.jpg") << "x";
  const std::string d = dir.string();
  EXPECT_EQ(aam::find_texture(d, "wood.png"), (dir / "wood.png").string());
  EXPECT_EQ(aam::find_texture(d, "WOOD.PNG"), (dir / "wood.png").string());
  EXPECT_EQ(aam::find_texture(d, "maps\\Light Map.JPG"), (dir / "Maps" / "light map.jpg").string());
  // An absolute path from the artist's machine: the bare name next to the file.
  EXPECT_EQ(aam::find_texture(d, "C:\\textures\\wood.png"), (dir / "wood.png").string());
  EXPECT_FALSE(aam::find_texture(d, "stone.png"));
  EXPECT_FALSE(aam::find_texture(d, "Maps")) << "a directory is not a texture";
  fs::remove_all(dir);
}

} // namespace
