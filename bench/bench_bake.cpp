// bench_bake: the baker's ray throughput beside raw Embree on the same rays,
// its scaling from one thread to two, and (--scale) a 1M-triangle scene at
// 4096 x 4096 as `aamopt bake` runs it, with its time and peak memory. See
// bench/README.md; the Cycles peer is bench/bake_peers.sh.
//
// The scene: the bundled cow (data/samples/spot.aam) on a ground plane with
// a few boxes around it, generated UVs at --resolution, a sun and a sky
// with --ao hemisphere rays per texel, 2 x 2 sub-samples.
//
// Rows:
//   bake        the direct pass (Integrator::direct_rows over every row of
//               every page): sub-samples, ray set-up, shading and tracing,
//               through aam_raytrace; rays traced / seconds
//   raw Embree  the very rays the bake traced (recorded in a separate run),
//               traced again by rtcOccluded1 / rtcIntersect1 on a scene built
//               here with the plain Embree API and the same build flags, one
//               loop, nothing else; rays / seconds
//   the ratio bake / raw (goal >= 0.8), and the bake on two threads against
//   one (goal >= 1.8).

#include "bake/geometry.h"
#include "bake/integrator.h"
#include "bake/texels.h"
#include "bake/uv_layer.h"
#include "normals.h"

#include "bench_timing.h"
#include "generators.h"

#include <aam/aamio.h>
#include <aam/image/image.h>
#include <aam/queries.h>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <vector>

extern char** environ;

namespace {

using aam::bench::Clock;
using aam::bench::load_average;
using aam::bench::seconds_since;
namespace baker = aam::filters::baker;

struct Options {
  int resolution = 512;
  int ao = 64;
  int repeat = 3;
  bool scale = false;
  std::string write_scene;           ///< --write-scene PATH: write the scene as AAM and stop
  std::string write_large;           ///< --write-large PATH: write the --scale scene as AAM and stop
  std::string export_in, export_out; ///< --export-obj IN OUT: IN's layer-1 UVs as OBJ vt, and stop
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::atoi(argv[++i]) : 0; };
    if (a == "--resolution")
      o.resolution = next();
    else if (a == "--ao")
      o.ao = next();
    else if (a == "--repeat")
      o.repeat = next();
    else if (a == "--scale")
      o.scale = true;
    else if (a == "--write-scene" && i + 1 < argc)
      o.write_scene = argv[++i];
    else if (a == "--write-large" && i + 1 < argc)
      o.write_large = argv[++i];
    else if (a == "--export-obj" && i + 2 < argc) {
      o.export_in = argv[++i];
      o.export_out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_bake [--resolution N] [--ao N] [--repeat N] [--scale]\n"
                           "       bench_bake --write-scene OUT.aam | --write-large OUT.aam | --export-obj "
                           "BAKED.aam OUT.obj\n");
      std::exit(2);
    }
  }
  return o;
}

/// The cow on a ground plane with four boxes around it.
aam::Document scene_document(const std::string& source_dir) {
  auto read = aam::read_file(source_dir + "/data/samples/spot.aam");
  if (!read.ok()) {
    std::fprintf(stderr, "bench_bake: cannot read %s/data/samples/spot.aam\n", source_dir.c_str());
    std::exit(1);
  }
  aam::Document doc = std::move(*read.document);
  const aam::Box box = aam::document_box(doc);
  aam::Object ground;
  ground.id = 1;
  ground.name = "ground";
  const float z = box.min.z, s = 3;
  ground.positions = {{-s, -s, z}, {s, -s, z}, {s, s, z}, {-s, s, z}};
  aam::Group g;
  g.triangles = {{{0, 1, 2}, 1}, {{0, 2, 3}, 1}};
  ground.groups.push_back(g);
  doc.objects.push_back(ground);
  for (int k = 0; k < 4; ++k) {
    aam::Object b;
    b.id = 2 + k;
    b.name = "box" + std::to_string(k);
    const float cx = (k & 1 ? 1.6f : -1.6f), cy = (k & 2 ? 1.6f : -1.6f), h = 0.4f;
    for (int v = 0; v < 8; ++v)
      b.positions.push_back({cx + (v & 1 ? h : -h), cy + (v & 2 ? h : -h), z + (v & 4 ? 2 * h : 0)});
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    aam::Group bg;
    for (const auto& f : faces) {
      bg.triangles.push_back({{uint32_t(f[0]), uint32_t(f[1]), uint32_t(f[2])}, 0});
      bg.triangles.push_back({{uint32_t(f[0]), uint32_t(f[2]), uint32_t(f[3])}, 0});
    }
    b.groups.push_back(bg);
    doc.objects.push_back(b);
  }
  return doc;
}

/// Writes `in`'s triangles as OBJ with their layer-1 UVs as `vt` (one
/// `o` per object), for a peer to bake into the same layout.
bool export_obj(const std::string& in, const std::string& out) {
  auto read = aam::read_file(in);
  if (!read.ok()) return false;
  // The smoothing-group normals the bake lit with, as `vn`: a peer must
  // shade the same surface (Blender's importer keeps them as custom normals).
  aam::Document doc = std::move(*read.document);
  aam::filters::normals(doc, aam::filters::NormalsOptions{});
  FILE* f = std::fopen(out.c_str(), "w");
  if (!f) return false;
  size_t v_base = 1, t_base = 1, n_base = 1;
  for (const aam::Object& o : doc.objects) {
    std::fprintf(f, "o %s\n", o.name.c_str());
    for (const aam::Vec3& p : o.positions)
      std::fprintf(f, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
    for (const aam::Vec2& t : o.tex_coords)
      std::fprintf(f, "vt %.9g %.9g\n", t.x, t.y);
    for (const aam::Vec3& n : o.normals)
      std::fprintf(f, "vn %.9g %.9g %.9g\n", n.x, n.y, n.z);
    for (const aam::Group& g : o.groups) {
      const int stream = aam::layer_stream(doc, o, g, 1);
      for (size_t i = 0; i < g.triangles.size(); ++i) {
        std::fprintf(f, "f");
        for (int k = 0; k < 3; ++k)
          std::fprintf(f, " %zu/%zu/%zu", v_base + g.triangles[i].v[k],
                       stream >= 0 ? t_base + g.tex[size_t(stream)][i][k] : size_t(1),
                       n_base + g.normal_indices[i][k]);
        std::fprintf(f, "\n");
      }
    }
    v_base += o.positions.size();
    t_base += o.tex_coords.size();
    n_base += o.normals.size();
  }
  return std::fclose(f) == 0;
}

/// A mask of the texels whose centre lies inside a layer-1 UV triangle of
/// `in` (resolution x resolution, 1 inside): where both tools bake the
/// surface itself, not padding. Written as grey PNG to `out`.
bool export_mask(const std::string& in, int resolution, const std::string& out) {
  auto read = aam::read_file(in);
  if (!read.ok()) return false;
  const aam::Document& doc = *read.document;
  aam::image::Image mask(resolution, resolution, 1);
  for (const aam::Object& o : doc.objects)
    for (const aam::Group& g : o.groups) {
      const int stream = aam::layer_stream(doc, o, g, 1);
      if (stream < 0) continue;
      for (const aam::TexTriangle& ti : g.tex[size_t(stream)]) {
        double px[3], py[3];
        for (int k = 0; k < 3; ++k) {
          px[k] = o.tex_coords[ti[k]].x * resolution;
          py[k] = (1 - o.tex_coords[ti[k]].y) * resolution;
        }
        const double det = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
        if (det == 0) continue;
        const int x0 = std::max(0, int(std::floor(std::min({px[0], px[1], px[2]}))));
        const int x1 = std::min(resolution - 1, int(std::ceil(std::max({px[0], px[1], px[2]}))));
        const int y0 = std::max(0, int(std::floor(std::min({py[0], py[1], py[2]}))));
        const int y1 = std::min(resolution - 1, int(std::ceil(std::max({py[0], py[1], py[2]}))));
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const double cx = x + 0.5 - px[0], cy = y + 0.5 - py[0];
            const double b1 = (cx * (py[2] - py[0]) - (px[2] - px[0]) * cy) / det;
            const double b2 = ((px[1] - px[0]) * cy - cx * (py[1] - py[0])) / det;
            if (b1 >= 0 && b2 >= 0 && b1 + b2 <= 1) mask.at(x, y)[0] = 1;
          }
      }
    }
  const std::string bytes = aam::image::encode_png(mask, 1.0, false);
  return aam::write_bytes_atomic(out, bytes).ok();
}

/// Runs the direct pass over every row of every page; returns rays traced.
uint64_t direct_pass(const baker::Integrator& integrator, const std::vector<baker::PageCover>& covers,
                     std::vector<baker::LightPage>* pages) {
  uint64_t total = 0;
  for (uint32_t p = 0; p < covers.size(); ++p) {
    std::vector<uint64_t> counts(covers[p].height, 0);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, covers[p].height, 1),
                      [&](const tbb::blocked_range<uint32_t>& r) {
                        for (uint32_t y = r.begin(); y < r.end(); ++y)
                          counts[y] = integrator.direct_rows(p, covers[p], y, y + 1, &(*pages)[p]);
                      });
    for (uint64_t c : counts)
      total += c;
  }
  return total;
}

/// The same rays through the plain Embree API: one device, one triangle
/// geometry, the robust flag and medium build quality (as aam_raytrace).
struct RawEmbree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  explicit RawEmbree(const aam::raytrace::TriangleSoup& soup) {
    device = rtcNewDevice(nullptr);
    scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree's own (padded) buffers: it may read past a vertex.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), soup.positions.size() / 3));
    std::copy(soup.positions.begin(), soup.positions.end(), v);
    auto* t = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), soup.indices.size() / 3));
    std::copy(soup.indices.begin(), soup.indices.end(), t);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
  }
  ~RawEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  /// Traces every logged ray; returns a checksum so nothing is optimized away.
  uint64_t trace(const baker::RayLog& log) const {
    uint64_t hits = 0;
    RTCIntersectContext context;
    for (const auto& row : log.rows)
      for (const baker::RayLog::Entry& e : row) {
        rtcInitIntersectContext(&context);
        if (e.occlusion) {
          RTCRay r;
          r.org_x = e.ray.org[0], r.org_y = e.ray.org[1], r.org_z = e.ray.org[2];
          r.dir_x = e.ray.dir[0], r.dir_y = e.ray.dir[1], r.dir_z = e.ray.dir[2];
          r.tnear = e.ray.tnear, r.tfar = e.ray.tfar, r.mask = 0xffffffff, r.flags = 0, r.time = 0, r.id = 0;
          rtcOccluded1(scene, &context, &r);
          hits += r.tfar < 0;
        } else {
          RTCRayHit rh;
          RTCRay& r = rh.ray;
          r.org_x = e.ray.org[0], r.org_y = e.ray.org[1], r.org_z = e.ray.org[2];
          r.dir_x = e.ray.dir[0], r.dir_y = e.ray.dir[1], r.dir_z = e.ray.dir[2];
          r.tnear = e.ray.tnear, r.tfar = e.ray.tfar, r.mask = 0xffffffff, r.flags = 0, r.time = 0, r.id = 0;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(scene, &context, &rh);
          hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
      }
    return hits;
  }
};

/// Runs `args` (argv[0] the program), returns wall seconds and peak RSS (MiB).
bool run_process(const std::vector<std::string>& args, double* seconds, double* peak_mib) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (std::string& a : copy)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  const Clock::time_point t0 = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  struct rusage usage {};
  if (wait4(pid, &status, 0, &usage) < 0) return false;
  *seconds = seconds_since(t0);
  *peak_mib = usage.ru_maxrss / 1024.0;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

} // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  if (!o.write_large.empty())
    return aam::write_file(aam::testing::make_large_mesh(1'000'000, 1), o.write_large).ok() ? 0 : 1;
  const std::string source_dir = AAM_SOURCE_DIR;
  aam::Document doc = scene_document(source_dir);
  if (!o.write_scene.empty()) return aam::write_file(doc, o.write_scene).ok() ? 0 : 1;
  if (!o.export_in.empty())
    return export_obj(o.export_in, o.export_out) &&
                   export_mask(o.export_in, o.resolution, o.export_out + ".mask.png")
               ? 0
               : 1;

  std::vector<std::string> notes;
  const baker::BakeScene scene = baker::build_scene(doc, "", &notes);
  std::string error;
  auto rays = aam::raytrace::Scene::build(scene.soup, &error);
  aam::filters::BakeOptions bo;
  bo.uv = aam::filters::BakeUv::Generate;
  bo.resolution = o.resolution;
  baker::UvLayer layer;
  if (aam::Status s = baker::make_uv_layer(doc, scene, bo, "bench", &layer, nullptr); !s.ok() || !rays) {
    std::fprintf(stderr, "bench_bake: %s%s\n", s.message.c_str(), error.c_str());
    return 1;
  }
  std::vector<baker::PageCover> covers;
  for (uint32_t p = 0; p < layer.layout.pages.size(); ++p)
    covers.push_back(baker::rasterize_page(layer.layout, p));
  baker::LightingSettings settings;
  baker::parse_suns("0.3,-0.5,0.8:1", &settings.lights.suns);
  settings.lights.sky = {0.3, 0.35, 0.4};
  settings.hemisphere_rays = o.ao;
  settings.samples = 2;
  baker::Integrator integrator(scene, *rays, layer.layout, settings);
  auto fresh_pages = [&]() {
    std::vector<baker::LightPage> pages;
    for (const baker::Page& p : layer.layout.pages)
      pages.emplace_back(p.width, p.height);
    return pages;
  };

  std::printf(
      "bench_bake: %zu triangles, %zu page(s) of %d x %d, %zu texels covered, sun + sky, %d hemisphere rays, "
      "2x2 sub-samples; load average %s\n",
      scene.triangles.size(), covers.size(), o.resolution, o.resolution,
      covers.empty() ? size_t(0) : covers[0].covered_count(), o.ao, load_average().c_str());

  // The rays, recorded once (one thread; recording is off the clock).
  baker::RayLog log;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    log.rows.resize(covers[0].height);
    std::vector<baker::LightPage> pages = fresh_pages();
    integrator.record(&log);
    std::vector<baker::PageCover> first = {covers[0]};
    direct_pass(integrator, first, &pages);
    integrator.record(nullptr);
  }
  size_t logged = 0;
  for (const auto& row : log.rows)
    logged += row.size();

  RawEmbree raw(scene.soup);
  double bake1 = 1e30, bake2 = 1e30, raw1 = 1e30;
  uint64_t traced = 0;
  for (int r = 0; r < o.repeat; ++r) {
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      std::vector<baker::LightPage> pages = fresh_pages();
      std::vector<baker::PageCover> first = {covers[0]};
      const Clock::time_point t0 = Clock::now();
      traced = direct_pass(integrator, first, &pages);
      bake1 = std::min(bake1, seconds_since(t0));
    }
    {
      const Clock::time_point t0 = Clock::now();
      volatile uint64_t sink = raw.trace(log);
      (void)sink;
      raw1 = std::min(raw1, seconds_since(t0));
    }
    {
      tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
      std::vector<baker::LightPage> pages = fresh_pages();
      std::vector<baker::PageCover> first = {covers[0]};
      const Clock::time_point t0 = Clock::now();
      direct_pass(integrator, first, &pages);
      bake2 = std::min(bake2, seconds_since(t0));
    }
  }
  if (traced != logged)
    std::printf("note: %llu rays traced, %zu recorded\n", (unsigned long long)traced, logged);
  const double bake_rate = traced / bake1, raw_rate = logged / raw1, two_rate = traced / bake2;
  const std::string title = "row (best of " + std::to_string(o.repeat) + ")";
  std::printf("\n%-44s %12s %12s\n", title.c_str(), "rays/s", "seconds");
  std::printf("%-44s %12.3g %12.3f\n", "bake direct pass, 1 thread", bake_rate, bake1);
  std::printf("%-44s %12.3g %12.3f\n", "raw rtcOccluded1/rtcIntersect1, same rays", raw_rate, raw1);
  std::printf("%-44s %12.3g %12.3f\n", "bake direct pass, 2 threads", two_rate, bake2);
  std::printf("\nbake / raw Embree, 1 thread: %.2f (goal >= 0.80)\n", bake_rate / raw_rate);
  std::printf("2 threads / 1 thread:        %.2fx (goal >= 1.8x)\n", bake1 / bake2);

  if (o.scale) {
    // 1M triangles at 4096 x 4096, 64 AO rays and a sun, as a user runs it.
    const std::string dir = std::filesystem::temp_directory_path() / "aamopt-bench-bake";
    std::filesystem::create_directories(dir);
    const aam::Document big = aam::testing::make_large_mesh(1'000'000, 1);
    const std::string in = dir + "/large.aam", out = dir + "/large_lit.aam";
    if (!aam::write_file(big, in).ok()) return 1;
    double seconds = 0, peak = 0;
    const bool ok = run_process({std::string(AAM_BINARY_DIR) + "/aamopt", "bake", in, "-o", out, "--uv",
                                 "generate", "--resolution", "4096", "--ao", "64", "--sun", "0.3,-0.5,0.8:1",
                                 "--sky", "0.3,0.3,0.3", "-q", "--json", dir + "/report.json"},
                                &seconds, &peak);
    std::printf(
        "\nscale: %zu triangles, 4096 x 4096, 64 AO rays, a sun (aamopt bake, 2 threads): %s, %.1f s, "
        "peak memory %.0f MiB (goal <= 2 GB = 1907 MiB)\n",
        big.triangle_count(), ok ? "ok" : "FAILED", seconds, peak);
    // The phases, from the bake's own report (its "timing" part).
    std::ifstream report(dir + "/report.json");
    std::string line;
    while (std::getline(report, line))
      if (line.find("\"phase\"") != std::string::npos || line.find("\"seconds\"") != std::string::npos ||
          line.find("\"rays_per_second\"") != std::string::npos ||
          line.find("\"texels_baked\"") != std::string::npos || line.find("\"pages\"") != std::string::npos ||
          line.find("\"charts\"") != std::string::npos)
        std::printf("  %s\n", line.c_str() + line.find_first_not_of(' '));
    std::filesystem::remove_all(dir);
  }
  return 0;
}
