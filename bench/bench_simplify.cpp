// bench_simplify: our simplifier beside meshoptimizer, PyMeshLab and
// fast-simplification on the three scans at 10 % and 1 % of the
// triangles, in one table with the error of every output measured by the
// same code (aam_measure); and broken UV seams on a mesh with two UV layers.
// See bench/README.md ("bench_simplify"). bench/simplify_peers.sh runs the
// Python peers first and hands their outputs to this driver (--peers).
//
// Outside the timed regions: reading the inputs (OpenMesh's PLY/OBJ reader
// into a Document, as `aamopt convert` does), flattening them to one
// position array and one index buffer, the copies every run starts from,
// writing the outputs, and measuring them. Timed, one thread, best and
// median of --repeat runs:
//   - "aamopt core": the simplifier's low-level core on the flat positions
//     and indices, the same arrays meshoptimizer gets;
//   - "aamopt filter": Filter::apply of the `simplify` filter (its
//     registration, as `aamopt optimize` runs it) on a copy of the Document;
//   - "meshoptimizer": meshopt_simplify of the Debian library (0.18) on the
//     same arrays, target_index_count = 3 * target, target_error = FLT_MAX
//     and options = 0 (no meshopt_SimplifyLockBorder), so only the count
//     stops it;
//   - the peers' rows come from their manifest (bench/peers/
//     simplify_peers.py times only their simplification call).
// Every output is written as a binary PLY to --out, read back through the
// same reader as the inputs, and measured against its input with
// aam::measure::surface_distance (symmetric Hausdorff and the mean of the
// worse direction, as fractions of the input's bounding-box diagonal).
//
// A small driver rather than Google Benchmark, like bench_parse and
// bench_filters: a few long runs on inputs read once, rows from another
// process, one table with ratios between rows.

// OpenMesh's VectorT leaves its values uninitialized on purpose, and g++ 12
// at -O3 warns where PropertyT::push_back copies a default one (placed in
// libstdc++'s allocator after inlining, so it cannot be scoped).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <aam/aamio.h>
#include <aam/filter.h>
#include <aam/mesh_files.h>

#include "bench_timing.h"
#include "core_filters.h"
#include "generators.h"
#include "heap_tuning.h"
#include "simplify/simplify_core.h"
#include "surface_distance.h"
#include "test_paths.h"
#include "uv_seams.h"


#include <meshoptimizer.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>
#include <vector>

namespace {

using aam::bench::Clock;
using aam::bench::load_average;
using aam::bench::measure_time;
using aam::bench::seconds_since;
using aam::bench::Timing;

struct InputMesh {
  const char* name;
  const char* path; ///< under the raw data directory
};
constexpr InputMesh kMeshes[] = {
    {"bunny", "draco/testdata/bun_zipper.ply"},
    {"nefertiti", "common-3d-test-models/data/nefertiti.obj"},
    {"igea", "common-3d-test-models/data/igea.ply"},
};

struct Options {
  std::string data; ///< raw data directory
  std::string out = "simplify_results";
  std::string peers; ///< the peers' manifest (CSV), or ""
  std::string csv;   ///< write the table as CSV here, or ""
  std::vector<std::string> meshes = {"bunny", "nefertiti", "igea"};
  std::vector<double> targets = {0.1, 0.01};
  int repeat = 5;
  int filter_repeat = 3;
  size_t textured = 200000; ///< make_large_mesh size for the seam check; 0 = skip
  size_t samples = aam::measure::kDefaultSamples;
  bool default_heap = false;
};

void usage() {
  std::puts(
      "usage: bench_simplify [--data DIR] [--out DIR] [--peers CSV] [--csv FILE] [--meshes a,b]\n"
      "                      [--targets 0.1,0.01] [--repeat R] [--filter-repeat R] [--textured N]\n"
      "                      [--samples N] [--default-heap]\n"
      "  --data DIR         the raw meshes (default $AAM_SHARED_DIR/data/raw, else ../shared/data/raw)\n"
      "  --out DIR          where every output mesh goes (default ./simplify_results)\n"
      "  --peers CSV        the manifest bench/peers/simplify_peers.py wrote: adds its rows, measured here\n"
      "  --csv FILE         also write the table as CSV\n"
      "  --meshes a,b       among bunny, nefertiti, igea (default all three)\n"
      "  --targets r,s      ratios of the input triangles (default 0.1,0.01)\n"
      "  --repeat R         timed runs of the core and meshoptimizer rows (default 5)\n"
      "  --filter-repeat R  timed runs of the filter rows (default 3)\n"
      "  --textured N       make_large_mesh(N) for the broken-seam count (default 200000; 0 = skip)\n"
      "  --samples N        quadrature points for the mean distance (default 200000)\n"
      "  --default-heap     glibc's default heap settings instead of aamopt's (cli/heap_tuning.h)");
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--data" && (v = value()))
      o.data = v;
    else if (a == "--out" && (v = value()))
      o.out = v;
    else if (a == "--peers" && (v = value()))
      o.peers = v;
    else if (a == "--csv" && (v = value()))
      o.csv = v;
    else if (a == "--meshes" && (v = value()))
      o.meshes = split_list(v);
    else if (a == "--targets" && (v = value())) {
      o.targets.clear();
      for (const std::string& t : split_list(v))
        o.targets.push_back(std::strtod(t.c_str(), nullptr));
    } else if (a == "--repeat" && (v = value()))
      o.repeat = std::max(1, std::atoi(v));
    else if (a == "--filter-repeat" && (v = value()))
      o.filter_repeat = std::max(1, std::atoi(v));
    else if (a == "--textured" && (v = value()))
      o.textured = std::strtoull(v, nullptr, 10);
    else if (a == "--samples" && (v = value()))
      o.samples = std::max<size_t>(1, std::strtoull(v, nullptr, 10));
    else if (a == "--default-heap")
      o.default_heap = true;
    else {
      usage();
      return a == "--help" || a == "-h" ? (std::exit(0), false) : false;
    }
  }
  return true;
}

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "bench_simplify: %s\n", message.c_str());
  std::exit(1);
}

/// A PLY, OBJ or OFF file as a Document with one object, as `aamopt convert`
/// reads it (aam::read_mesh_file: our own PLY reader decodes igea.ply's
/// triangle strips as MeshLab does).
aam::Document read_mesh_file(const std::string& path) {
  std::optional<aam::Format> format = aam::format_from_path(path);
  if (!format || *format == aam::Format::Aam) die(path + ": expected a PLY, OBJ, OFF or STL file");
  aam::Document doc;
  if (aam::Status s = aam::read_mesh_file(path, *format, "mesh", &doc); !s.ok()) die(s.message);
  return doc;
}

/// Positions (x y z per vertex) and one index buffer, three per triangle:
/// what meshoptimizer and the simplifier's core take.
struct FlatMesh {
  std::vector<float> xyz;
  std::vector<uint32_t> indices;
  size_t vertex_count() const { return xyz.size() / 3; }
  size_t triangle_count() const { return indices.size() / 3; }
};

FlatMesh flatten(const aam::Document& doc) {
  const aam::measure::TriangleSoup soup = aam::measure::soup_from_document(doc);
  FlatMesh m;
  m.xyz.reserve(soup.positions.size() * 3);
  for (const aam::Vec3& p : soup.positions)
    m.xyz.insert(m.xyz.end(), {p.x, p.y, p.z});
  m.indices = soup.indices;
  return m;
}

/// Binary little-endian PLY (float x y z; uchar count, int indices), the
/// layout the peers' script writes too. Vertices no triangle uses are left
/// out, so the file holds exactly the output surface.
void write_ply(const std::string& path, const std::vector<float>& xyz, const uint32_t* indices,
               size_t index_count) {
  const size_t n = xyz.size() / 3;
  std::vector<uint32_t> remap(n, UINT32_MAX);
  std::vector<float> v;
  for (size_t i = 0; i < index_count; ++i) {
    uint32_t& r = remap[indices[i]];
    if (r == UINT32_MAX) {
      r = static_cast<uint32_t>(v.size() / 3);
      v.insert(v.end(), xyz.begin() + 3 * indices[i], xyz.begin() + 3 * indices[i] + 3);
    }
  }
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(v.size() / 3) +
                      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                      std::to_string(index_count / 3) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
  const size_t head = bytes.size();
  bytes.resize(head + v.size() * 4 + index_count / 3 * 13);
  char* p = bytes.data() + head;
  std::memcpy(p, v.data(), v.size() * 4);
  p += v.size() * 4;
  for (size_t t = 0; t < index_count / 3; ++t) {
    *p++ = 3;
    for (int k = 0; k < 3; ++k) {
      const int32_t i = static_cast<int32_t>(remap[indices[3 * t + k]]);
      std::memcpy(p, &i, 4);
      p += 4;
    }
  }
  const aam::Status s = aam::write_bytes_atomic(path, bytes);
  if (!s.ok()) die(path + ": " + s.message);
}

/// One row of the table.
struct Row {
  std::string mesh;
  double ratio = 0;
  size_t input_triangles = 0, target = 0;
  std::string tool;
  size_t triangles = 0;
  Timing time;
  int runs = 0;
  std::string output;            ///< the output file
  aam::measure::Distances error; ///< fractions of the input's diagonal
  bool measured = false;
  std::string note;
};

/// Measures `row.output` against the input's soup: the file goes through
/// the same reader as the inputs, whichever tool wrote it.
void measure_row(Row& row, const aam::measure::TriangleSoup& input, size_t samples) {
  const aam::Document out = read_mesh_file(row.output);
  const aam::measure::TriangleSoup soup = aam::measure::soup_from_document(out);
  row.triangles = soup.triangle_count();
  aam::measure::DistanceOptions options;
  options.samples = samples;
  const aam::measure::DistanceResult r = aam::measure::surface_distance(input, soup, options);
  if (!r.status.ok()) {
    row.note += " (measure failed: " + r.status.message + ")";
    return;
  }
  row.error = r.distance.fraction(r.distance.symmetric);
  row.measured = true;
}

/// The simplify filter's parameters for a target triangle count.
aam::ParamSet simplify_params(const aam::Filter& f, size_t target) {
  aam::ParamSet p = aam::ParamSet::defaults(f.info());
  const std::string e = p.set(f.info(), "target_triangles", static_cast<int64_t>(target));
  if (!e.empty()) die("simplify parameters: " + e);
  return p;
}

void apply_or_die(const aam::Filter& f, aam::Document& doc, const aam::ParamSet& params) {
  aam::Progress progress;
  const aam::FilterResult r = f.apply(doc, params, progress);
  if (!r.status.ok()) die(f.info().id + " failed: " + r.status.message);
}

std::string percent(double ratio) {
  char b[32];
  std::snprintf(b, sizeof b, "%g%%", ratio * 100);
  return b;
}

std::string file_tag(const std::string& mesh, double ratio) {
  char b[64];
  std::snprintf(b, sizeof b, "%s_%gpct", mesh.c_str(), ratio * 100);
  return b;
}

/// The peers' manifest: '#' lines (versions, load) and CSV rows.
struct Peers {
  std::vector<std::string> comments;
  std::vector<Row> rows;
};

Peers read_peers(const std::string& path) {
  std::ifstream in(path);
  if (!in) die(path + ": cannot read the peers' manifest");
  Peers p;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      p.comments.push_back(line.substr(line.find_first_not_of("# ")));
      continue;
    }
    if (header) { // mesh,input,ratio,input_triangles,target,tool,triangles,best_s,median_s,runs,output
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string item;
    while (std::getline(s, item, ','))
      f.push_back(item);
    if (f.size() < 11) die(path + ": a row with fewer than 11 fields: " + line);
    Row r;
    r.mesh = f[0];
    r.ratio = std::strtod(f[2].c_str(), nullptr);
    r.input_triangles = std::strtoull(f[3].c_str(), nullptr, 10);
    r.target = std::strtoull(f[4].c_str(), nullptr, 10);
    r.tool = f[5];
    r.triangles = std::strtoull(f[6].c_str(), nullptr, 10);
    r.time = {std::strtod(f[7].c_str(), nullptr), std::strtod(f[8].c_str(), nullptr)};
    r.runs = std::atoi(f[9].c_str());
    r.output = f[10];
    p.rows.push_back(r);
  }
  return p;
}

const Row* find_row(const std::vector<Row>& rows, const std::string& mesh, double ratio,
                    const std::string& tool) {
  for (const Row& r : rows)
    if (r.mesh == mesh && std::fabs(r.ratio - ratio) < 1e-12 && r.tool == tool) return &r;
  return nullptr;
}

std::string ratio_text(double a, double b) {
  if (!(b > 0)) return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", a / b);
  return s;
}

} // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse_args(argc, argv, opt)) return 2;
  if (opt.data.empty()) {
    const auto shared = aam::testing::shared_dir();
    opt.data = shared ? *shared + "/data/raw" : aam::testing::source_dir() + "/../shared/data/raw";
  }
  if (!opt.default_heap) aam::cli::tune_heap();
  aam::silence_openmesh();
  std::error_code ec;
  std::filesystem::create_directories(opt.out, ec);
  if (ec) die(opt.out + ": " + ec.message());

  std::printf("bench_simplify: load average at start: %s (%ld cores online); heap: %s\n",
              load_average().c_str(), sysconf(_SC_NPROCESSORS_ONLN),
              opt.default_heap ? "glibc defaults" : "aamopt's tuning (cli/heap_tuning.h)");
  std::printf("meshoptimizer %d.%d (Debian): meshopt_simplify(target_index_count = 3 * target, "
              "target_error = FLT_MAX, options = 0)\n",
              MESHOPTIMIZER_VERSION / 1000, MESHOPTIMIZER_VERSION % 1000 / 10);

  Peers peers;
  if (!opt.peers.empty()) {
    peers = read_peers(opt.peers);
    for (const std::string& c : peers.comments)
      std::printf("%s\n", c.c_str());
  }

  const aam::Filter& simplify = aam::filters::simplify_filter();
  std::vector<Row> rows;
  for (const std::string& name : opt.meshes) {
    const InputMesh* spec = nullptr;
    for (const InputMesh& m : kMeshes)
      if (name == m.name) spec = &m;
    if (!spec) die("unknown mesh " + name + " (bunny, nefertiti, igea)");
    const std::string path = opt.data + "/" + spec->path;
    const aam::Document doc = read_mesh_file(path);
    const FlatMesh flat = flatten(doc);
    const aam::measure::TriangleSoup input = aam::measure::soup_from_document(doc);
    const size_t n = flat.triangle_count();
    std::printf("%s: %s, %zu triangles, %zu vertices\n", name.c_str(), path.c_str(), n, flat.vertex_count());

    for (const double ratio : opt.targets) {
      const size_t target = static_cast<size_t>(std::llround(ratio * double(n)));
      const std::string tag = file_tag(name, ratio);
      auto base = [&](const std::string& tool) {
        Row r;
        r.mesh = name;
        r.ratio = ratio;
        r.input_triangles = n;
        r.target = target;
        r.tool = tool;
        return r;
      };

      // meshoptimizer on the same arrays, timed alternately with the core.
      Row mopt_row = base("meshoptimizer");
      std::vector<uint32_t> mopt_dst(flat.indices.size());
      size_t mopt_count = 0;
      // The core, on the flat arrays (no attributes, no smoothing masks, one region).
      {
        Row r = base("aamopt core");
        namespace core = aam::filters::simplify_core;
        core::CoreMesh m;
        m.vertex_count = flat.vertex_count();
        m.positions = flat.xyz.data();
        m.indices = flat.indices.data();
        m.index_count = flat.indices.size();
        core::CoreOptions o;
        o.target_triangles = target;
        core::CoreResult result;
        // note: the core and meshoptimizer run alternately, so that the
        // machine's slow phases cost both and t/mopt holds still.
        std::tie(r.time, mopt_row.time) = aam::bench::measure_time_alternating(
            opt.repeat,
            [&] {
              const auto t0 = Clock::now();
              core::CoreResult res = core::simplify_mesh(m, o);
              const double s = seconds_since(t0);
              result = std::move(res); // the previous result is freed off the clock
              return s;
            },
            [&] {
              const auto t0 = Clock::now();
              mopt_count =
                  meshopt_simplify(mopt_dst.data(), flat.indices.data(), flat.indices.size(), flat.xyz.data(),
                                   flat.vertex_count(), 3 * sizeof(float), 3 * target, FLT_MAX, 0, nullptr);
              return seconds_since(t0);
            });
        r.runs = opt.repeat;
        mopt_row.runs = opt.repeat;
        r.output = opt.out + "/" + tag + "_aamopt-core.ply";
        write_ply(r.output, result.positions, result.indices.data(), result.indices.size());
        char note[160];
        std::snprintf(note, sizeof note, "  (%zu interior, %zu feature, %zu locked vertices; %zu passes)",
                      result.stats.interior_vertices, result.stats.feature_vertices,
                      result.stats.locked_vertices, result.stats.passes);
        r.note = note;
        rows.push_back(r);
      }
      // The filter, on a copy of the Document.
      {
        Row r = base("aamopt filter");
        const aam::ParamSet params = simplify_params(simplify, target);
        aam::Document result;
        r.time = measure_time(opt.filter_repeat, [&] {
          aam::Document copy = doc;
          const auto t0 = Clock::now();
          apply_or_die(simplify, copy, params);
          const double s = seconds_since(t0);
          result = std::move(copy);
          return s;
        });
        r.runs = opt.filter_repeat;
        r.output = opt.out + "/" + tag + "_aamopt-filter.ply";
        const FlatMesh out = flatten(result);
        write_ply(r.output, out.xyz, out.indices.data(), out.indices.size());
        rows.push_back(r);
      }
      // meshoptimizer's row, after ours as before.
      mopt_row.output = opt.out + "/" + tag + "_meshoptimizer.ply";
      write_ply(mopt_row.output, flat.xyz, mopt_dst.data(), mopt_count);
      rows.push_back(mopt_row);
      for (const Row& p : peers.rows)
        if (p.mesh == name && std::fabs(p.ratio - ratio) < 1e-12) {
          rows.push_back(p);
          if (p.input_triangles != n)
            rows.back().note = "input read with " + std::to_string(p.input_triangles) + " triangles";
        }
      for (Row& r : rows)
        if (r.mesh == name && std::fabs(r.ratio - ratio) < 1e-12 && !r.measured)
          measure_row(r, input, opt.samples);
    }
  }

  // The table.
  std::printf("\n%-10s %-6s %-20s %8s %9s %9s %10s %10s %8s %8s %8s\n", "mesh", "target", "tool", "tris",
              "best s", "median s", "Hausdorff", "mean", "t/mopt", "H/mlab", "mean/mlab");
  for (const Row& r : rows) {
    const Row* mopt = find_row(rows, r.mesh, r.ratio, "meshoptimizer");
    const Row* mlab = find_row(rows, r.mesh, r.ratio, "pymeshlab");
    std::printf("%-10s %-6s %-20s %8zu %9.4f %9.4f %10.3e %10.3e %8s %8s %8s%s\n", r.mesh.c_str(),
                percent(r.ratio).c_str(), r.tool.c_str(), r.triangles, r.time.best, r.time.median,
                r.error.hausdorff, r.error.mean,
                mopt ? ratio_text(r.time.best, mopt->time.best).c_str() : "-",
                mlab ? ratio_text(r.error.hausdorff, mlab->error.hausdorff).c_str() : "-",
                mlab ? ratio_text(r.error.mean, mlab->error.mean).c_str() : "-", r.note.c_str());
  }
  std::printf(
      "(Hausdorff: symmetric; mean: of the worse direction; both fractions of the input's bounding-box "
      "diagonal, aam_measure. t/mopt: best time / meshoptimizer's best; H/mlab, mean/mlab: error / "
      "PyMeshLab's.)\n");

  // Broken seams on a generated mesh with two UV layers (the filter only:
  // the core and meshoptimizer rows above have no UVs to keep).
  size_t total_broken = 0;
  bool seams_checked = false;
  if (opt.textured > 0) {
    const aam::Document tex = aam::testing::make_large_mesh(opt.textured, 1);
    const size_t n = tex.triangle_count();
    std::printf(
        "\ntextured: make_large_mesh(%zu, 1): %zu triangles, %zu vertices, %zu texture vertices, "
        "2 UV layers (layer 0: 8x8-quad charts, jittered UVs; layer 1: 12x12, shifted by 5), %zu groups "
        "on 4 sub-materials, smoothing masks per 16x16 quads; `simplify` filter with its defaults\n",
        opt.textured, n, tex.objects[0].positions.size(), tex.objects[0].tex_coords.size(),
        tex.objects[0].groups.size());
    const aam::measure::TriangleSoup input = aam::measure::soup_from_document(tex);
    std::printf("%-6s %8s %8s %10s %5s %7s %8s %8s %10s %7s %8s %9s %9s %6s\n", "target", "tris", "time s",
                "Hausdorff", "layer", "charts", "seam in", "seam out", "straddling", "torn", "max gap",
                "tex dev", "(max)", "broken");
    for (const double ratio : opt.targets) {
      const size_t target = static_cast<size_t>(std::llround(ratio * double(n)));
      const aam::ParamSet params = simplify_params(simplify, target);
      aam::Document out;
      const Timing t = measure_time(1, [&] {
        aam::Document copy = tex;
        const auto t0 = Clock::now();
        apply_or_die(simplify, copy, params);
        const double sec = seconds_since(t0);
        out = std::move(copy);
        return sec;
      });
      const std::string path = opt.out + "/textured_" + std::to_string(opt.textured) + "_" +
                               file_tag("tris", ratio).substr(5) + "_aamopt-filter.aam";
      const aam::Status ws = aam::write_file(out, path);
      if (!ws.ok()) die(path + ": " + ws.message);
      const aam::measure::DistanceResult d =
          aam::measure::surface_distance(input, aam::measure::soup_from_document(out));
      const double h = d.status.ok() ? d.distance.fraction(d.distance.symmetric).hausdorff : -1;
      const aam::bench::SeamReport rep = aam::bench::count_broken_seams(tex, out);
      if (!rep.error.empty()) die("seams: " + rep.error);
      seams_checked = true;
      total_broken += rep.broken();
      for (const aam::bench::SeamLayerReport& l : rep.layers)
        std::printf("%-6s %8zu %8.3f %10.3e %5d %7zu %8zu %8zu %10zu %7zu %8.3f %9.2e %9.2e %6zu\n",
                    percent(ratio).c_str(), out.triangle_count(), t.best, h, l.layer, l.input_charts,
                    l.input_seam_vertices, l.output_seam_vertices, l.straddling_triangles, l.torn_vertices,
                    l.max_gap, l.mean_deviation, l.max_deviation, l.broken());
    }
    std::printf(
        "(per layer: charts and seam vertices of the input, seam vertices of the output; broken = "
        "straddling triangles + torn vertices, see bench/uv_seams.h; max gap: the largest distance "
        "between the preimages of one vertex's corners, in mean input edge lengths (torn above 0.01); "
        "tex dev: |preimage - position| per corner, mean and max, fraction of the diagonal)\n");
  }

  // The goals.
  int met = 0, total = 0;
  for (const std::string& name : opt.meshes)
    for (const double ratio : opt.targets) {
      const Row* core = find_row(rows, name, ratio, "aamopt core");
      const Row* mopt = find_row(rows, name, ratio, "meshoptimizer");
      const Row* mlab = find_row(rows, name, ratio, "pymeshlab");
      if (core && mopt) {
        const double x = core->time.best / mopt->time.best;
        ++total;
        met += x <= 1.5;
        std::printf("goal %-10s %-4s time  <= 1.5x meshoptimizer: %s (%.2fx%s)\n", name.c_str(),
                    percent(ratio).c_str(), x <= 1.5 ? "met   " : "MISSED", x,
                    x <= 1.5 ? "" : (", " + ratio_text(x, 1.5) + "x over the goal").c_str());
      }
      if (core && mlab) {
        const double x = core->error.hausdorff / mlab->error.hausdorff;
        ++total;
        met += x <= 1.0;
        std::printf("goal %-10s %-4s error <= PyMeshLab's (Hausdorff): %s (%.2fx)\n", name.c_str(),
                    percent(ratio).c_str(), x <= 1.0 ? "met   " : "MISSED", x);
      }
    }
  if (seams_checked) {
    ++total;
    met += total_broken == 0;
    std::printf("goal textured mesh: zero broken seams at every target: %s (%zu broken)\n",
                total_broken == 0 ? "met   " : "MISSED", total_broken);
  }
  if (total) std::printf("goals met: %d of %d\n", met, total);

  if (!opt.csv.empty()) {
    std::ofstream f(opt.csv);
    f << "mesh,target,tool,input_triangles,target_triangles,triangles,best_s,median_s,runs,hausdorff,mean\n";
    for (const Row& r : rows) {
      char line[512];
      std::snprintf(line, sizeof line, "%s,%g,%s,%zu,%zu,%zu,%.6f,%.6f,%d,%.4e,%.4e\n", r.mesh.c_str(),
                    r.ratio, r.tool.c_str(), r.input_triangles, r.target, r.triangles, r.time.best,
                    r.time.median, r.runs, r.error.hausdorff, r.error.mean);
      f << line;
    }
  }
  std::printf("load average at end: %s\n", load_average().c_str());
  return 0;
}
