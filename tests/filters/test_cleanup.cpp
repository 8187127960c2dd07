// cleanup: duplicate materials (names ignored or not), unused sub-materials
// with wrapped group ids, empty groups and objects (parents, bones,
// animated and user-data objects kept), object renumbering, Full frames,
// characters, the filter registration, and the real exporter files.
#include "cleaning_checks.h"
#include "cleanup.h"
#include "core_filters.h"
#include "generators.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <map>

namespace aam {
namespace {

using filters::cleanup;
using filters::CleanupOptions;
using filters::CleanupReport;

Material standard(int32_t id, const std::string& name, Color diffuse, const std::string& texture) {
  Material m;
  m.id = id;
  m.name = name;
  m.class_name = "Standard";
  m.ambient = Color{0.1f, 0.1f, 0.1f};
  m.diffuse = diffuse;
  m.specular = Color{1, 1, 1};
  m.transparency = 0.0f;
  m.shininess = 0.25f;
  m.primary.flag = texture.empty() ? Flag::No : Flag::Yes;
  if (!texture.empty()) m.primary.texture.file = texture;
  m.secondary.flag = Flag::No;
  return m;
}

/// An object with one triangle in one group with id `group`, at height z.
Object& add_object(Document& doc, const std::string& name, int32_t material, int32_t group, float z) {
  Object& o = doc.objects.emplace_back();
  o.id = static_cast<int32_t>(doc.objects.size() - 1);
  o.name = name;
  o.material_id = material;
  o.positions = {{0, 0, z}, {1, 0, z}, {0, 1, z}};
  Group& g = o.groups.emplace_back();
  g.id = group;
  g.triangles.push_back({{0, 1, 2}, 1});
  return o;
}

/// Materials: 0 "Red", 1 "Red copy" (equal but for the name), 2 "Blue",
/// 3 "Red" (equal to 0, name too), 4 unused, 5 like 0 but its texture has
/// `Fi: PYRAMIDAL` (a field XVR ignores, but the materials differ).
/// Objects use 1, 2, 3, 5 and none; group ids follow the exporters'
/// convention (equal to the MatID).
Document duplicate_materials() {
  Document doc;
  const Color red{1, 0, 0}, blue{0, 0, 1}, green{0, 1, 0};
  doc.materials.push_back(standard(0, "Red", red, "brick.png"));
  doc.materials.push_back(standard(1, "Red copy", red, "brick.png"));
  doc.materials.push_back(standard(2, "Blue", blue, ""));
  doc.materials.push_back(standard(3, "Red", red, "brick.png"));
  doc.materials.push_back(standard(4, "Unused", green, "grass.png"));
  doc.materials.push_back(standard(5, "Red filtered", red, "brick.png"));
  doc.materials[5].primary.texture.filtering = "PYRAMIDAL";
  add_object(doc, "UsesRedCopy", 1, 1, 0);
  add_object(doc, "UsesBlue", 2, 2, 1);
  add_object(doc, "UsesRed", 3, 3, 2);
  add_object(doc, "UsesFiltered", 5, 5, 3);
  add_object(doc, "NoMaterial", -1, 0, 4);
  return doc;
}

TEST(CleanupMaterials, MergesIdenticalMaterialsIgnoringNames) {
  const Document before = duplicate_materials();
  ASSERT_EQ(check_document(before), "");
  Document doc = before;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  // 1 and 3 merge into 0; 4 is unused; 2 and 5 stay. Mat# 0..2.
  EXPECT_EQ(r.materials_merged, 2u);
  EXPECT_EQ(r.materials_removed, 1u);
  ASSERT_EQ(doc.materials.size(), 3u);
  for (int32_t i = 0; i < 3; ++i)
    EXPECT_EQ(doc.materials[size_t(i)].id, i);
  EXPECT_EQ(doc.materials[0].name, "Red"); // the first of equal materials stays
  EXPECT_EQ(doc.materials[1].name, "Blue");
  EXPECT_EQ(doc.materials[2].name, "Red filtered");
  EXPECT_EQ(doc.materials[2].primary.texture.filtering, "PYRAMIDAL"); // its texture block is intact
  EXPECT_EQ(doc.materials[0].primary.texture.file, "brick.png");
  const int32_t expected_ids[] = {0, 1, 0, 2, -1};
  const int32_t expected_groups[] = {0, 1, 0, 2, 0};
  ASSERT_EQ(doc.objects.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(doc.objects[i].material_id, expected_ids[i]) << doc.objects[i].name;
    EXPECT_EQ(doc.objects[i].groups[0].id, expected_groups[i]) << doc.objects[i].name;
  }
  EXPECT_EQ(r.material_ids_changed, 4u);
  EXPECT_EQ(r.group_ids_changed, 4u);
  // Every triangle renders with the same fields as before.
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

TEST(CleanupMaterials, MatchNamesKeepsDifferentlyNamedMaterials) {
  const Document before = duplicate_materials();
  Document doc = before;
  CleanupOptions options;
  options.match_names = true;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, options, &r).ok());
  // Only 3 ("Red") merges into 0; 1 ("Red copy") stays.
  EXPECT_EQ(r.materials_merged, 1u);
  EXPECT_EQ(r.materials_removed, 1u);
  ASSERT_EQ(doc.materials.size(), 4u);
  EXPECT_EQ(doc.materials[1].name, "Red copy");
  const int32_t expected_ids[] = {1, 2, 0, 3, -1};
  for (size_t i = 0; i < 5; ++i)
    EXPECT_EQ(doc.objects[i].material_id, expected_ids[i]) << doc.objects[i].name;
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

TEST(CleanupMaterials, OptionsTurnStepsOff) {
  Document doc = duplicate_materials();
  CleanupOptions options;
  options.merge_materials = false;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, options, &r).ok());
  EXPECT_EQ(r.materials_merged, 0u);
  EXPECT_EQ(r.materials_removed, 2u); // 0 and 4: no object names them
  EXPECT_EQ(doc.materials.size(), 4u);

  Document keep = duplicate_materials();
  options = CleanupOptions{};
  options.remove_unused_materials = false;
  ASSERT_TRUE(cleanup(keep, options, &r).ok());
  EXPECT_EQ(r.materials_merged, 2u);
  EXPECT_EQ(r.materials_removed, 0u);
  EXPECT_EQ(keep.materials.size(), 4u); // 0, 2, 4, 5
  EXPECT_EQ(keep.materials[2].name, "Unused");
}

/// A multi-material of 4 sub-materials: 0 red, 1 blue, 2 green, 3 equal to 1
/// but named differently. Object "A" has groups with ids 1, 5 (wraps to 1),
/// 6 (wraps to 2) and 3; object "B" one group with id 9 (wraps to 1).
/// Sub-material 0 is never selected. (A negative id under a multi-material
/// is an error for the reader, so files never hold one.)
Document wrapped_multi() {
  Document doc;
  Material multi;
  multi.id = 0;
  multi.name = "Multi #1";
  multi.class_name = "Multi";
  multi.sub_materials.emplace();
  multi.sub_materials->push_back(standard(0, "Red", {1, 0, 0}, "red.png"));
  multi.sub_materials->push_back(standard(1, "Blue", {0, 0, 1}, "blue.png"));
  multi.sub_materials->push_back(standard(2, "Green", {0, 1, 0}, ""));
  multi.sub_materials->push_back(standard(3, "Blue again", {0, 0, 1}, "blue.png"));
  doc.materials.push_back(std::move(multi));
  Object& a = add_object(doc, "A", 0, 1, 0);
  for (int32_t id : {5, 6, 3}) {
    Group& g = a.groups.emplace_back();
    g.id = id;
    const uint32_t v = static_cast<uint32_t>(a.positions.size());
    const float x = float(a.groups.size());
    a.positions.insert(a.positions.end(), {{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
    g.triangles.push_back({{v, v + 1, v + 2}, 1});
  }
  add_object(doc, "B", 0, 9, 5);
  return doc;
}

TEST(CleanupMaterials, DropsUnusedSubMaterialsAndUnwrapsGroupIds) {
  const Document before = wrapped_multi();
  ASSERT_EQ(check_document(before), "");
  Document doc = before;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  // Selected: 1, 2, 3 (1 by ids 1, 5, 9; 2 by 6; 3 by 3). 0 is dropped, 3
  // merges into 1: the list becomes [Blue, Green].
  EXPECT_EQ(r.sub_materials_removed, 1u);
  EXPECT_EQ(r.sub_materials_merged, 1u);
  const auto& subs = *doc.materials[0].sub_materials;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0].name, "Blue");
  EXPECT_EQ(subs[1].name, "Green");
  EXPECT_EQ(subs[0].id, 0);
  EXPECT_EQ(subs[1].id, 1);
  const std::vector<int32_t> a_ids = {0, 0, 1, 0};
  ASSERT_EQ(doc.objects[0].groups.size(), a_ids.size());
  for (size_t g = 0; g < a_ids.size(); ++g)
    EXPECT_EQ(doc.objects[0].groups[g].id, a_ids[g]) << g;
  EXPECT_EQ(doc.objects[1].groups[0].id, 0);
  EXPECT_EQ(r.group_ids_changed, 5u); // 1, 5, 6, 3 of A and 9 of B
  // Per triangle, the sub-material it renders with has the same fields.
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

TEST(CleanupMaterials, PrunedMultiMaterialsThatBecomeEqualMerge) {
  // Two multi-materials [A, B, C] and [A, B, D], each used for its first two
  // sub-materials only: after pruning both are [A, B] and merge.
  Document doc;
  for (int m = 0; m < 2; ++m) {
    Material multi;
    multi.id = m;
    multi.name = "Multi " + std::to_string(m);
    multi.class_name = "Multi";
    multi.sub_materials.emplace();
    multi.sub_materials->push_back(standard(0, "A", {1, 0, 0}, "a.png"));
    multi.sub_materials->push_back(standard(1, "B", {0, 1, 0}, "b.png"));
    multi.sub_materials->push_back(standard(2, m == 0 ? "C" : "D", {0, 0, float(m)}, ""));
    doc.materials.push_back(std::move(multi));
  }
  for (int m = 0; m < 2; ++m) {
    Object& o = add_object(doc, "O" + std::to_string(m), m, 0, float(m));
    Group& g = o.groups.emplace_back();
    g.id = 1;
    g.triangles.push_back({{2, 1, 0}, 1});
  }
  const Document before = doc;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(r.sub_materials_removed, 2u);
  EXPECT_EQ(r.materials_merged, 1u);
  ASSERT_EQ(doc.materials.size(), 1u);
  EXPECT_EQ(doc.materials[0].sub_materials->size(), 2u);
  EXPECT_EQ(doc.objects[1].material_id, 0);
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

TEST(CleanupMaterials, NestedMultiMaterialsKeepEveryTriangleOnItsSubMaterial) {
  const Document before = testing::make_nested_multimaterial(2, 3);
  Document doc = before;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  // Every top-level sub-material is selected (group ids 0..2), and nested
  // levels are kept whole.
  EXPECT_EQ(r.sub_materials_removed, 0u);
  EXPECT_EQ(doc.materials.size(), 2u);
  testing::expect_valid_round_trip(doc);
}

// ---- groups and objects ----------------------------------------------------------

Track ps_track() {
  Track t;
  t.kind = TrackKind::PsSam;
  t.frames = {0, 10};
  t.values = {0, 0, 0, 1, 2, 3};
  return t;
}

/// A character document: objects
///   0 Empty (nothing)                      -> removed
///   1 OnlyEmptyGroup (one empty group)     -> group removed, then removed
///   2 Parent (no triangles, parent of 3)   -> kept
///   3 Child (Par: 2, a triangle and an empty group) -> kept, group removed
///   4 Animated (no triangles, a track)     -> kept
///   5 Bone (no triangles, TM:)             -> kept
///   6 ChainTop (no triangles, parent of 7) -> removed once 7 is
///   7 ChainLeaf (no triangles, Par: 6)     -> removed
///   8 UserData (no triangles, a UserProp)  -> kept
///   9 NullProp (vertices, UserProp (null)) -> removed
Document empty_objects() {
  Document doc;
  doc.header = Header::Character;
  doc.animation_mode = AnimationMode::Keyframe;
  doc.frame_count = 100;
  doc.materials.push_back(standard(0, "Skin", {0.8f, 0.6f, 0.5f}, ""));
  const char* names[] = {"Empty", "OnlyEmptyGroup", "Parent",    "Child",    "Animated",
                         "Bone",  "ChainTop",       "ChainLeaf", "UserData", "NullProp"};
  for (int i = 0; i < 10; ++i) {
    Object& o = doc.objects.emplace_back();
    o.id = i;
    o.name = names[i];
    o.material_id = 0;
  }
  doc.objects[1].groups.emplace_back().id = 0;
  Object& child = doc.objects[3];
  child.parent = 2;
  child.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  child.groups.emplace_back().triangles.push_back({{0, 1, 2}, 1});
  child.groups.emplace_back().id = 3;
  doc.objects[4].anim_ctrl = Flag::Yes;
  doc.objects[4].tracks.push_back(ps_track());
  doc.objects[5].transform = std::array<float, 15>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1};
  doc.objects[7].parent = 6;
  doc.objects[8].user_prop = "attach=hand";
  doc.objects[9].user_prop = "(null)";
  doc.objects[9].positions = {{5, 5, 5}};
  return doc;
}

TEST(CleanupObjects, RemovesEmptyGroupsAndObjectsButKeepsNodes) {
  const Document before = empty_objects();
  ASSERT_EQ(check_document(before), "");
  Document doc = before;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(r.groups_removed, 2u);
  EXPECT_EQ(r.objects_removed, 5u);
  EXPECT_EQ(r.empty_objects_kept, 4u);
  const std::vector<std::string> kept = {"Parent", "Child", "Animated", "Bone", "UserData"};
  ASSERT_EQ(doc.objects.size(), kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(doc.objects[i].name, kept[i]);
    EXPECT_EQ(doc.objects[i].id, static_cast<int32_t>(i)); // renumbered 0..n-1
  }
  EXPECT_EQ(doc.objects[1].parent, 0); // Child follows Parent (2 -> 0)
  EXPECT_EQ(doc.objects[0].parent, -1);
  EXPECT_EQ(doc.objects[1].groups.size(), 1u);
  EXPECT_EQ(r.object_ids_changed, 5u);
  EXPECT_EQ(doc.objects[2].tracks.size(), 1u);
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);

  // With remove_empty_objects off only the groups go.
  Document groups_only = before;
  CleanupOptions options;
  options.remove_empty_objects = false;
  ASSERT_TRUE(cleanup(groups_only, options, &r).ok());
  EXPECT_EQ(groups_only.objects.size(), 10u);
  EXPECT_EQ(r.groups_removed, 2u);
}

TEST(CleanupObjects, SkinnedDocumentsKeepEveryObject) {
  Document doc = empty_objects();
  doc.objects[3].skin.flag = Flag::Yes;
  doc.objects[3].skin.lines = {"0 1.0"};
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(r.objects_removed, 0u);
  EXPECT_EQ(doc.objects.size(), 10u);
  EXPECT_EQ(r.groups_removed, 2u);
  for (size_t i = 0; i < doc.objects.size(); ++i)
    EXPECT_EQ(doc.objects[i].id, static_cast<int32_t>(i));
}

TEST(CleanupObjects, IdsThatWereNotSequentialAreKept) {
  Document doc;
  for (int32_t id : {10, 20, 30}) {
    Object& o = doc.objects.emplace_back();
    o.id = id;
    o.name = "O" + std::to_string(id);
  }
  doc.objects[0].positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  doc.objects[0].groups.emplace_back().triangles.push_back({{0, 1, 2}, 0});
  doc.objects[2].parent = 10;
  doc.objects[2].positions = doc.objects[0].positions;
  doc.objects[2].groups = doc.objects[0].groups;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(r.objects_removed, 1u);
  ASSERT_EQ(doc.objects.size(), 2u);
  EXPECT_EQ(doc.objects[0].id, 10);
  EXPECT_EQ(doc.objects[1].id, 30);
  EXPECT_EQ(doc.objects[1].parent, 10);
  EXPECT_EQ(r.object_ids_changed, 0u);
}

TEST(CleanupObjects, FullAnimationKeepsItsFrames) {
  Document doc = testing::make_full_animation(4, 16, 3);
  // An object without triangles, with positions in every frame: removed.
  Object& helper = doc.objects.emplace_back();
  helper.id = 2;
  helper.name = "Helper";
  helper.positions = {{0, 0, 0}};
  helper.frame_positions.assign(3, std::vector<Vec3>{{1, 1, 1}});
  doc.objects[0].groups.emplace_back().id = 7; // an empty group
  ASSERT_EQ(check_document(doc), "");
  const Document before = doc;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(r.objects_removed, 1u);
  EXPECT_EQ(r.groups_removed, 1u);
  testing::expect_frames(doc, 4);
  ASSERT_EQ(doc.objects.size(), 2u);
  EXPECT_EQ(doc.objects[1].parent, 0); // Anchor's Par: still names the strip
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

TEST(CleanupObjects, CharacterKeepsEveryBone) {
  const Document before = testing::make_character_all_tracks(5);
  Document doc = before;
  CleanupReport r;
  ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(doc.objects.size(), before.objects.size());
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    EXPECT_EQ(doc.objects[i].parent, before.objects[i].parent);
    EXPECT_EQ(doc.objects[i].tracks.size(), before.objects[i].tracks.size());
  }
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

// ---- the filter --------------------------------------------------------------------

TEST(CleanupFilter, DescribesItsParametersAndReportsCounts) {
  const Filter& f = filters::cleanup_filter();
  const FilterInfo& info = f.info();
  EXPECT_EQ(info.id, "cleanup");
  const ParamSpec* names = info.find_param("match_names");
  ASSERT_NE(names, nullptr);
  EXPECT_EQ(std::get<bool>(names->default_value), filters::kCleanupDefaults.match_names);
  for (const char* p :
       {"remove_empty_groups", "remove_empty_objects", "merge_materials", "remove_unused_materials"})
    EXPECT_NE(info.find_param(p), nullptr) << p;
  Document doc = duplicate_materials();
  Progress progress;
  FilterResult result = f.apply(doc, ParamSet::defaults(info), progress);
  ASSERT_TRUE(result.status.ok());
  std::map<std::string, OutputValue> out;
  for (const FilterOutput& o : result.outputs)
    out[o.name] = o.value;
  EXPECT_EQ(std::get<int64_t>(out.at("materials_merged")), 2);
  EXPECT_EQ(std::get<int64_t>(out.at("materials_removed")), 1);
  EXPECT_NE(result.summary.find("2 merged, 1 unused removed"), std::string::npos) << result.summary;

  // Cleaning twice changes nothing more.
  Document again = doc;
  CleanupReport r;
  ASSERT_TRUE(cleanup(again, filters::kCleanupDefaults, &r).ok());
  EXPECT_EQ(first_difference(again, doc), "");
}

TEST(CleanupRealFiles, KeepsEveryTriangleOnItsMaterial) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    SCOPED_TRACE(path);
    ReadResult read = read_file(path);
    ASSERT_TRUE(read.ok()) << (read.error() ? read.error()->format() : "");
    const Document before = std::move(*read.document);
    Document doc = before;
    CleanupReport r;
    ASSERT_TRUE(cleanup(doc, filters::kCleanupDefaults, &r).ok());
    EXPECT_EQ(doc.triangle_count(), before.triangle_count());
    EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
    EXPECT_LE(doc.materials.size(), before.materials.size());
    for (size_t m = 0; m < doc.materials.size(); ++m)
      EXPECT_EQ(doc.materials[m].id, static_cast<int32_t>(m));
    testing::expect_valid_round_trip(doc);
  }
}

} // namespace
} // namespace aam
