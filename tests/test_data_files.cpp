// Every AAM file in data/ keeps the writer's promises, and the bundled
// sample has what its source has.
#include "roundtrip_check.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> aam_files_in_data() {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(aam::testing::data_dir())) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".aam" || ext == ".AAM")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(DataFiles, EveryAamFileReadsCleanlyAndRoundTrips) {
  const std::vector<std::string> files = aam_files_in_data();
  // data/spec holds the format document's five examples, data/samples the sample scene.
  ASSERT_GE(files.size(), 6u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    aam::Document doc;
    ASSERT_NO_FATAL_FAILURE(aam::testing::expect_clean_read(slurp(f), f, &doc));
    aam::testing::expect_round_trips(doc);
  }
}

TEST(DataFiles, TheSpotSampleHasItsSourcesCounts) {
  // data/README.md: converted from spot.obj, whose listing in the shared
  // SOURCES.md gives 2930 vertices, 3225 texture coordinates, 5856 faces.
  aam::ReadResult r = aam::read_file(aam::testing::data_dir() + "/samples/spot.aam");
  ASSERT_TRUE(r.ok());
  const aam::Document& doc = *r.document;
  ASSERT_EQ(doc.objects.size(), 1u);
  const aam::Object& o = doc.objects[0];
  EXPECT_EQ(o.positions.size(), 2930u);
  EXPECT_EQ(o.tex_coords.size(), 3225u);
  EXPECT_EQ(o.triangle_count(), 5856u);
  ASSERT_EQ(o.groups.size(), 1u);
  EXPECT_EQ(o.groups[0].tex_stream_count(), 1);
  EXPECT_FALSE(doc.smoothing_groups_enabled) << "OBJ has no smoothing groups";
}

} // namespace
