// bench_render: `aamopt render`'s drawing speed on a 100k-triangle scene at
// 1024 x 1024 (the goal of the lightmap issue: at least a megapixel in well
// under a second on 2 cores), one and two threads, with and without 2 x 2
// supersampling, and the PNG encoding apart. No peer: the goal is absolute.
// See bench/README.md.
#include "bench_timing.h"
#include "generators.h"
#include "normals.h"

#include <aam/image/image.h>
#include <aam/render/render.h>

#include <tbb/global_control.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: bench_render [--repeat N]\n");
      return 2;
    }
  }
  aam::Document doc = aam::testing::make_large_mesh(100000, 1);
  if (!aam::filters::normals(doc, aam::filters::NormalsOptions{}).ok()) return 1;
  aam::render::RenderOptions o;
  o.width = o.height = 1024;
  o.up = aam::render::UpAxis::Y; // the generated terrain's up
  std::printf("bench_render: %zu triangles, %d x %d pixels, best and median of %d; load average %s\n\n",
              doc.triangle_count(), o.width, o.height, repeat, aam::bench::load_average().c_str());
  std::printf("%-34s %10s %10s %10s %12s\n", "row", "best s", "median s", "Mrays/s", "encode_png s");
  for (bool supersample : {false, true})
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      o.supersample = supersample;
      aam::image::Image img;
      const aam::bench::Timing draw = aam::bench::measure_time(repeat, [&] {
        const auto t0 = aam::bench::Clock::now();
        if (!aam::render::render(doc, o, &img).ok()) std::exit(1);
        return aam::bench::seconds_since(t0);
      });
      const aam::bench::Timing png = aam::bench::measure_time(repeat, [&] {
        const auto t0 = aam::bench::Clock::now();
        const std::string bytes = aam::image::encode_png(img, 1);
        return aam::bench::seconds_since(t0);
      });
      const double rays = double(o.width) * o.height * (supersample ? 4 : 1);
      const std::string row = std::string(supersample ? "render, 2x2 supersampled" : "render") + ", " +
                              std::to_string(threads) + (threads == 1 ? " thread" : " threads");
      std::printf("%-34s %10.3f %10.3f %10.1f %12.3f\n", row.c_str(), draw.best, draw.median,
                  rays / draw.best / 1e6, png.best);
    }
  std::printf("\ngoal: 1 Mpixel in well under a second on 2 threads (the render row, 2 threads)\n");
  return 0;
}
