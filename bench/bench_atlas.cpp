// bench_atlas: the lightmap charter and packer (filters/bake/atlas) on the
// real exporter files and on generated height fields: charts, fill, stretch
// and time for chart angles, LSCM against ARAP and two stretch limits. This
// is the measurement behind AtlasOptions' defaults (chart_angle 66, LSCM,
// max_stretch 1.02); see bench/README.md. The real files come from
// ../shared/data/aam-real (or $AAM_SHARED_DIR); without them only the
// generated rows run.
#include "bake/atlas.h"

#include "bench_timing.h"
#include "generators.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

namespace baker = aam::filters::baker;

void sweep(const std::vector<aam::Document>& docs) {
  std::printf("%-5s %6s %7s %8s %9s %10s %12s %9s %8s\n", "", "angle", "stretch", "charts", "per tri",
              "mean fill", "fill >= 700", "rms L2", "seconds");
  for (auto method : {baker::ChartMethod::Lscm, baker::ChartMethod::Arap})
    for (double angle : {30.0, 45.0, 60.0, 66.0, 75.0, 89.0})
      for (double stretch : {1.02, 1.1}) {
        size_t charts = 0, tris = 0;
        double fill = 0, l2 = 0, seconds = 0, fill_large = 0;
        int large = 0;
        for (const aam::Document& doc : docs) {
          baker::AtlasOptions options;
          options.chart_angle = angle;
          options.method = method;
          options.max_stretch = stretch;
          baker::Atlas atlas;
          const auto t0 = aam::bench::Clock::now();
          if (!baker::make_atlas(doc, options, &atlas).ok()) std::exit(1);
          seconds += aam::bench::seconds_since(t0);
          charts += atlas.stats.charts;
          tris += atlas.stats.triangles;
          fill += atlas.stats.fill;
          l2 += atlas.stats.stretch_l2 * atlas.stats.stretch_l2;
          if (atlas.stats.triangles >= 700) {
            fill_large += atlas.stats.fill;
            ++large;
          }
        }
        std::printf("%-5s %6.0f %7.2f %8zu %9.3f %9.1f%% %11.1f%% %9.4f %8.2f\n",
                    method == baker::ChartMethod::Lscm ? "LSCM" : "ARAP", angle, stretch, charts,
                    double(charts) / double(std::max<size_t>(tris, 1)), 100 * fill / double(docs.size()),
                    100 * fill_large / std::max(large, 1), std::sqrt(l2 / double(docs.size())), seconds);
      }
}

} // namespace

/// One CSV row per real file with the default options, beside xatlas'
/// rows in bench/atlas_peers.sh: name, triangles, charts, pages, fill, L2
/// stretch, seconds (best of 3).
int per_file(int resolution) {
  std::printf("# aamopt atlas (LSCM, chart_angle 66, max_stretch 1.02), resolution %d, padding 2\n",
              resolution);
  for (const std::string& path : aam::testing::real_files()) {
    aam::ReadResult r = aam::read_file(path);
    if (!r.ok()) return 1;
    baker::AtlasOptions options;
    options.resolution = resolution;
    baker::Atlas atlas;
    const aam::bench::Timing t = aam::bench::measure_time(3, [&] {
      const auto t0 = aam::bench::Clock::now();
      if (!baker::make_atlas(*r.document, options, &atlas).ok()) std::exit(1);
      return aam::bench::seconds_since(t0);
    });
    std::string name = path.substr(path.find_last_of('/') + 1);
    name = name.substr(0, name.find_last_of('.'));
    std::printf("%s,%zu,%zu,%zu,%.4f,%.4f,%.3f\n", name.c_str(), atlas.stats.triangles, atlas.stats.charts,
                atlas.pages, atlas.stats.fill, atlas.stats.stretch_l2, t.best);
  }
  return 0;
}

int main(int argc, char** argv) {
  bool large_only = false;
  int csv_resolution = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--generated-only") {
      large_only = true;
    } else if (a == "--per-file" && i + 1 < argc) {
      csv_resolution = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_atlas [--generated-only] | --per-file RESOLUTION\n");
      return 2;
    }
  }
  if (csv_resolution > 0) return per_file(csv_resolution);
  std::printf("bench_atlas: load average %s\n", aam::bench::load_average().c_str());
  if (!large_only) {
    std::vector<aam::Document> docs;
    for (const std::string& path : aam::testing::real_files()) {
      aam::ReadResult r = aam::read_file(path);
      if (r.ok()) docs.push_back(std::move(*r.document));
    }
    if (docs.empty()) {
      std::printf("\nthe real files (../shared/data/aam-real or $AAM_SHARED_DIR) are absent: no sweep\n");
    } else {
      std::printf("\nsweep over the %zu real files (fill: covered texels / texels, per file, averaged)\n\n",
                  docs.size());
      sweep(docs);
    }
  }
  std::printf("\ngenerated height fields (testing::make_large_mesh), defaults\n\n");
  for (size_t n : {size_t(20000), size_t(200000), size_t(1000000)}) {
    const aam::Document doc = aam::testing::make_large_mesh(n, 1);
    baker::Atlas atlas;
    const auto t0 = aam::bench::Clock::now();
    if (!baker::make_atlas(doc, {}, &atlas).ok()) return 1;
    const double seconds = aam::bench::seconds_since(t0);
    std::printf(
        "%8zu triangles: %7zu charts, %zu page(s), fill %.1f %%, density spread %.4f, L2 %.4f, %.2f s\n",
        doc.triangle_count(), atlas.stats.charts, atlas.pages, 100 * atlas.stats.fill,
        atlas.stats.density_spread, atlas.stats.stretch_l2, seconds);
  }
  return 0;
}
