// bench_filters: how fast the core filters run on a large mesh with two UV
// layers, in one run, and how `reorder` compares with calling meshoptimizer
// directly on the same index buffer. See bench/README.md.
//
// Outside the timed regions: generating the mesh (aam::testing::
// make_large_mesh), preparing each step's input (weld's output for normals,
// weld + normals for split, ...), copying the input for every run, and
// destroying the result. Timed: one Filter::apply through the filter's
// registration (X_filter(), default parameters, as `aamopt optimize` runs
// it), or weld + normals + split back to back on one copy, or the direct
// meshoptimizer calls on an index buffer flattened beforehand. One thread;
// best and median of --repeat runs.
//
// The direct row is what a caller holding a plain index buffer would do:
// meshopt_optimizeVertexCache on each group's index range (each group is a
// draw call) and one meshopt_optimizeVertexFetchRemap over the whole buffer.
// reorder does that plus what a document needs: each group's FIFO miss count
// before and after (the report, and the check that keeps a group's order
// when the optimizer does not improve it), the triangle permutation
// recovered from meshoptimizer's output so the TI: streams, normal indices
// and smoothing masks move with their triangles, applying the vertex remap
// to positions, every frame, colors and indices, and the texture-vertex and
// normal remaps.
//
// A small driver rather than Google Benchmark, like bench_parse: each
// measurement is one long run on a document built once and shared, inputs
// must be copied outside the clock, and the output is one table with ratios.

#include <aam/aamio.h>
#include <aam/filter.h>

#include "bench_timing.h"
#include "core_filters.h"
#include "generators.h"
#include "heap_tuning.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using aam::bench::Clock;
using aam::bench::load_average;
using aam::bench::seconds_since;
using aam::bench::Timing;
constexpr auto measure = aam::bench::measure_time;

struct Options {
  size_t triangles = 1'000'000;
  int repeat = 5;
  uint32_t seed = 1;
  bool reorder_only = false;
  bool default_heap = false;
};

void usage() {
  std::puts("usage: bench_filters [--triangles N] [--repeat R] [--seed S] [--reorder-only] [--default-heap]\n"
            "  --triangles N   mesh size (default 1000000; two UV layers, 6 groups, 4 sub-materials)\n"
            "  --repeat R      timed runs per row, best and median reported (default 5)\n"
            "  --seed S        make_large_mesh seed (default 1)\n"
            "  --reorder-only  only the reorder and meshoptimizer rows\n"
            "  --default-heap  glibc's default heap settings instead of aamopt's (cli/heap_tuning.h)");
}

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--triangles" && (v = value()))
      o.triangles = std::strtoull(v, nullptr, 10);
    else if (a == "--repeat" && (v = value()))
      o.repeat = std::max(1, std::atoi(v));
    else if (a == "--seed" && (v = value()))
      o.seed = static_cast<uint32_t>(std::strtoul(v, nullptr, 10));
    else if (a == "--reorder-only")
      o.reorder_only = true;
    else if (a == "--default-heap")
      o.default_heap = true;
    else {
      usage();
      return a == "--help" || a == "-h" ? (std::exit(0), false) : false;
    }
  }
  return true;
}

/// Applies `f` with its defaults; exits on failure (a benchmark of a failing
/// filter means nothing).
void apply_or_die(const aam::Filter& f, aam::Document& doc) {
  aam::Progress progress;
  aam::FilterResult r = f.apply(doc, aam::ParamSet::defaults(f.info()), progress);
  if (!r.status.ok()) {
    std::fprintf(stderr, "bench_filters: %s failed: %s\n", f.info().id.c_str(), r.status.message.c_str());
    std::exit(1);
  }
}

/// Copies `input` (off the clock), times `filters` applied in order, and
/// destroys the result off the clock.
double time_filters(const aam::Document& input, const std::vector<const aam::Filter*>& filters) {
  aam::Document doc = input;
  const auto start = Clock::now();
  for (const aam::Filter* f : filters)
    apply_or_die(*f, doc);
  const double s = seconds_since(start);
  return s;
}

/// The document's I: indices, group after group, and the group ranges.
struct IndexBuffer {
  std::vector<uint32_t> indices;
  std::vector<std::pair<size_t, size_t>> groups; ///< [begin, end) in indices
  size_t vertex_count = 0;
};

/// One object's buffer (the generated mesh has one object).
IndexBuffer flatten(const aam::Object& o) {
  IndexBuffer b;
  b.vertex_count = o.positions.size();
  for (const aam::Group& g : o.groups) {
    const size_t begin = b.indices.size();
    for (const aam::Triangle& t : g.triangles)
      b.indices.insert(b.indices.end(), t.v.begin(), t.v.end());
    b.groups.emplace_back(begin, b.indices.size());
  }
  return b;
}

/// The direct meshoptimizer calls; returns the seconds they took.
double time_direct(const IndexBuffer& input, std::vector<uint32_t>* out_indices) {
  std::vector<uint32_t> optimized(input.indices.size()), remap(input.vertex_count);
  const auto start = Clock::now();
  for (const auto& [begin, end] : input.groups)
    meshopt_optimizeVertexCache(optimized.data() + begin, input.indices.data() + begin, end - begin,
                                input.vertex_count);
  meshopt_optimizeVertexFetchRemap(remap.data(), optimized.data(), optimized.size(), input.vertex_count);
  const double s = seconds_since(start);
  if (out_indices) *out_indices = std::move(optimized);
  return s;
}

/// FIFO-16 misses per triangle, the cache emptied at each group (reorder's
/// report uses the same model).
double acmr(const IndexBuffer& b, const std::vector<uint32_t>& indices) {
  size_t misses = 0;
  for (const auto& [begin, end] : b.groups)
    misses += meshopt_analyzeVertexCache(indices.data() + begin, end - begin, b.vertex_count, 16, 0, 0)
                  .vertices_transformed;
  return indices.empty() ? 0.0 : double(misses) / double(indices.size() / 3);
}

double doc_acmr(const aam::Document& doc) {
  const IndexBuffer b = flatten(doc.objects.at(0));
  return acmr(b, b.indices);
}

struct Row {
  std::string name;
  size_t triangles = 0;
  Timing time;
  std::string note;
};

void print_row(const Row& r) {
  std::printf("%-34s %10zu %9.4f %9.4f %9.2f %9.2f  %s\n", r.name.c_str(), r.triangles, r.time.best,
              r.time.median, double(r.triangles) / 1e6 / r.time.best,
              double(r.triangles) / 1e6 / r.time.median, r.note.c_str());
}

std::string counts(const aam::Document& doc) {
  size_t tex = 0;
  for (const aam::Object& o : doc.objects)
    tex += o.tex_coords.size();
  return std::to_string(doc.vertex_count()) + " V, " + std::to_string(tex) + " TV";
}

} // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse_args(argc, argv, opt)) return 2;
  using namespace aam::filters;
  // The heap settings aamopt runs with (cli/heap_tuning.h), unless asked not to.
  if (!opt.default_heap) aam::cli::tune_heap();
  std::printf("heap: %s\n",
              opt.default_heap ? "glibc defaults (--default-heap)" : "aamopt's tuning (cli/heap_tuning.h)");

  std::printf("load average at start: %s (%ld cores online)\n", load_average().c_str(),
              sysconf(_SC_NPROCESSORS_ONLN));
  auto t0 = Clock::now();
  const aam::Document mesh = aam::testing::make_large_mesh(opt.triangles, opt.seed);
  const size_t triangles = mesh.triangle_count();
  std::printf("mesh: make_large_mesh(%zu, %u): %zu triangles, %s, 2 UV layers, %zu groups; made in %.2f s\n",
              opt.triangles, opt.seed, triangles, counts(mesh).c_str(), mesh.objects[0].groups.size(),
              seconds_since(t0));

  const aam::Filter &weld = weld_filter(), &normals = normals_filter(), &split = split_filter(),
                    &reorder = reorder_filter();
  std::vector<Row> rows;

  // Each step's input, prepared once.
  aam::Document welded, with_normals, split_doc;
  if (!opt.reorder_only) {
    welded = mesh;
    apply_or_die(weld, welded);
    with_normals = welded;
    apply_or_die(normals, with_normals);
    split_doc = with_normals;
    apply_or_die(split, split_doc);
    std::printf("after weld: %s; after split: %s\n", counts(welded).c_str(), counts(split_doc).c_str());

    rows.push_back({"weld", triangles, measure(opt.repeat, [&] { return time_filters(mesh, {&weld}); }), ""});
    rows.push_back({"normals", welded.triangle_count(),
                    measure(opt.repeat, [&] { return time_filters(welded, {&normals}); }), ""});
    rows.push_back({"split", with_normals.triangle_count(),
                    measure(opt.repeat, [&] { return time_filters(with_normals, {&split}); }), ""});
    rows.push_back({"weld + normals + split", triangles,
                    measure(opt.repeat,
                            [&] {
                              return time_filters(mesh, {&weld, &normals, &split});
                            }),
                    ""});
  }

  // reorder beside meshoptimizer on the same index buffer: the generated
  // mesh (separate texture indices), then the split output (pre-split).
  struct ReorderCase {
    const char* what;
    const aam::Document* doc;
  };
  std::vector<ReorderCase> cases = {{"generated", &mesh}};
  if (!opt.reorder_only) cases.push_back({"after split", &split_doc});
  std::vector<std::pair<size_t, size_t>> pairs; // rows of (reorder, direct)
  for (const ReorderCase& c : cases) {
    const IndexBuffer buffer = flatten(c.doc->objects.at(0));
    aam::Document reordered = *c.doc;
    apply_or_die(reorder, reordered);
    std::vector<uint32_t> direct_indices;
    time_direct(buffer, &direct_indices);
    char note[128];
    std::snprintf(note, sizeof note, "ACMR %.3f -> %.3f", acmr(buffer, buffer.indices), doc_acmr(reordered));
    rows.push_back({std::string("reorder (") + c.what + ")", c.doc->triangle_count(),
                    measure(opt.repeat, [&] { return time_filters(*c.doc, {&reorder}); }), note});
    std::snprintf(note, sizeof note, "ACMR %.3f -> %.3f", acmr(buffer, buffer.indices),
                  acmr(buffer, direct_indices));
    rows.push_back({std::string("meshoptimizer direct (") + c.what + ")", c.doc->triangle_count(),
                    measure(opt.repeat, [&] { return time_direct(buffer, nullptr); }), note});
    pairs.emplace_back(rows.size() - 2, rows.size() - 1);
  }

  std::printf("\n%-34s %10s %9s %9s %9s %9s\n", "step", "triangles", "best s", "median s", "Mtri/s",
              "(median)");
  for (const Row& r : rows)
    print_row(r);
  std::printf(
      "(Mtri/s = 10^6 input triangles per second; best and median of %d runs; one thread; ACMR: FIFO 16)\n",
      opt.repeat);
  for (const auto& [a, b] : pairs)
    std::printf("%s / %s: %.2fx the time (best), %.2fx (median)\n", rows[a].name.c_str(),
                rows[b].name.c_str(), rows[a].time.best / rows[b].time.best,
                rows[a].time.median / rows[b].time.median);
  if (!opt.reorder_only) {
    const double rate = double(triangles) / 1e6 / rows[3].time.best;
    std::printf("goal: weld + normals + split >= 5 M triangles/s on one core: %s (%.2f M/s)\n",
                rate >= 5.0 ? "met" : "MISSED", rate);
  }
  std::printf("load average at end: %s\n", load_average().c_str());
  return 0;
}
