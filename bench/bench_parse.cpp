// bench_parse: how fast aamio reads AAM text and binary, next to OpenMesh's
// OBJ reader on the same mesh, in one run. See bench/README.md.
//
// Outside the timed regions: generating the mesh (aam::testing::
// make_large_mesh), writing it as AAM text (aam::write_string, shortest
// floats, CR LF), AAM binary and OBJ (v, vt, f v/vt; to a temporary file).
// Timed: aam::read_memory on each buffer, aam::read_file on the text file,
// and OpenMesh::IO::read_mesh on the OBJ file (texture coordinates requested),
// each on one thread, the best of --repeat runs. Documents and meshes are
// destroyed after the clock stops. End to end: the whole `aamopt validate`
// process on the text file (start, read, parse, texture checks, exit: what a
// user waits for), timed alternately with the read_file row so that a slow
// phase of the machine costs both.
//
// A small driver rather than Google Benchmark: each measurement is one long
// run (0.05 to a few seconds) on inputs of 50+ MB that must be built once
// and shared, the OBJ row reads a file, and the output is one table with
// ratios between rows, which Google Benchmark's per-benchmark reports do not
// give without post-processing.

// OpenMesh's VectorT leaves its values uninitialized on purpose, and g++ 12
// at -O3 warns where PropertyT::push_back copies a default one (the warning
// is placed in libstdc++'s allocator, after inlining, so it cannot be
// scoped to the OpenMesh includes).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <aam/aamio.h>

#include "bench_timing.h"
#include "generators.h"

// note: MeshIO.hh must come before the kernel header (OpenMesh requirement).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <tuple>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace {

using aam::bench::Clock;
using aam::bench::load_average;
using aam::bench::seconds_since;
using aam::bench::Timing;
constexpr auto measure = aam::bench::measure_time;

struct Options {
  size_t triangles = 1'000'000;
  int repeat = 5;
  int obj_repeat = 3;
  int precision = -1;
  uint32_t seed = 1;
  bool skip_obj = false;
  bool skip_process = false;
  std::string keep_dir; ///< write the inputs there and keep them
};

/// The directory of this executable (aamopt is built beside it).
std::string executable_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  return std::filesystem::path(std::string(buf, static_cast<size_t>(n))).parent_path().string();
}

/// Runs `argv` with stdout and stderr on /dev/null; its exit code (-1 when
/// it could not start or did not exit normally).
int run_quietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

void usage() {
  std::puts("usage: bench_parse [--triangles N] [--repeat R] [--obj-repeat R] [--precision P]\n"
            "                   [--seed S] [--no-obj] [--no-process] [--keep DIR]\n"
            "  --triangles N   mesh size (default 1000000: ~130 MB of text, ~70 MB binary)\n"
            "  --repeat R      timed runs per AAM row, best reported (default 5)\n"
            "  --obj-repeat R  timed runs of the OpenMesh OBJ row (default 3)\n"
            "  --precision P   write the text with P decimals (default: shortest floats)\n"
            "  --no-obj        skip the OpenMesh OBJ row\n"
            "  --no-process    skip the end-to-end row (the aamopt validate process)\n"
            "  --keep DIR      write mesh.aam, mesh_binary.aam and mesh.obj to DIR and keep them");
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
    else if (a == "--obj-repeat" && (v = value()))
      o.obj_repeat = std::max(1, std::atoi(v));
    else if (a == "--precision" && (v = value()))
      o.precision = std::atoi(v);
    else if (a == "--seed" && (v = value()))
      o.seed = static_cast<uint32_t>(std::strtoul(v, nullptr, 10));
    else if (a == "--no-obj")
      o.skip_obj = true;
    else if (a == "--no-process")
      o.skip_process = true;
    else if (a == "--keep" && (v = value()))
      o.keep_dir = v;
    else {
      usage();
      return a == "--help" || a == "-h" ? (std::exit(0), false) : false;
    }
  }
  return true;
}

/// The mesh as OBJ: every position, every texture vertex (the shared
/// TV_List, so the float data equals the AAM file's), faces with layer 0.
std::string to_obj(const aam::Document& doc) {
  std::string out;
  out.reserve(doc.triangle_count() * 48 + doc.vertex_count() * 40);
  char buf[64];
  auto num = [&](float f) {
    out += ' ';
    out.append(buf, std::to_chars(buf, buf + sizeof buf, f).ptr);
  };
  auto idx = [&](uint32_t i) { out.append(buf, std::to_chars(buf, buf + sizeof buf, i + 1).ptr); };
  size_t v_base = 0, t_base = 0;
  for (const aam::Object& o : doc.objects) {
    out += "o ";
    out += o.name;
    out += '\n';
    for (const aam::Vec3& p : o.positions) {
      out += 'v';
      num(p.x);
      num(p.y);
      num(p.z);
      out += '\n';
    }
    for (const aam::Vec2& t : o.tex_coords) {
      out += "vt";
      num(t.x);
      num(t.y);
      out += '\n';
    }
    for (const aam::Group& g : o.groups) {
      const bool uv = !g.tex[0].empty();
      for (size_t i = 0; i < g.triangles.size(); ++i) {
        out += 'f';
        for (int k = 0; k < 3; ++k) {
          out += ' ';
          idx(static_cast<uint32_t>(v_base + g.triangles[i].v[k]));
          if (uv) {
            out += '/';
            idx(static_cast<uint32_t>(t_base + g.tex[0][i][k]));
          }
        }
        out += '\n';
      }
    }
    v_base += o.positions.size();
    t_base += o.tex_coords.size();
  }
  return out;
}

bool write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(f);
}

struct Row {
  std::string name;
  size_t bytes = 0;
  Timing time;
};

void print_row(const Row& r, size_t triangles) {
  std::printf("%-26s %10.1f %9.4f %9.4f %9.1f %9.2f\n", r.name.c_str(), double(r.bytes) / 1e6, r.time.best,
              r.time.median, double(r.bytes) / 1e6 / r.time.best, double(triangles) / 1e6 / r.time.best);
}

} // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse_args(argc, argv, opt)) return 2;
  omlog().disable();

  std::printf("load average at start: %s (%ld cores online)\n", load_average().c_str(),
              sysconf(_SC_NPROCESSORS_ONLN));
  auto t0 = Clock::now();
  const aam::Document doc = aam::testing::make_large_mesh(opt.triangles, opt.seed);
  const size_t triangles = doc.triangle_count();
  size_t tex_vertices = 0;
  for (const aam::Object& o : doc.objects)
    tex_vertices += o.tex_coords.size();
  aam::WriteOptions text_opt;
  text_opt.precision = opt.precision;
  const std::string text = aam::write_string(doc, text_opt);
  aam::WriteOptions bin_opt;
  bin_opt.encoding = aam::Encoding::Binary;
  const std::string binary = aam::write_string(doc, bin_opt);
  std::printf("mesh: make_large_mesh(%zu, %u): %zu triangles, %zu vertices, %zu texture vertices, "
              "2 UV layers; generated and written in %.2f s\n",
              opt.triangles, opt.seed, triangles, doc.vertex_count(), tex_vertices, seconds_since(t0));
  std::printf("text: %s floats, CR LF\n", opt.precision < 0
                                              ? "shortest round-trip"
                                              : (std::to_string(opt.precision) + "-decimal").c_str());

  // Check once, untimed, that both parse to the document.
  for (const std::string* bytes : {&text, &binary}) {
    aam::ReadResult r = aam::read_memory(*bytes);
    if (!r.ok()) {
      std::fprintf(stderr, "bench_parse: generated file does not read: %s\n", r.error()->format().c_str());
      return 1;
    }
    if (opt.precision < 0 && aam::first_difference(doc, *r.document) != "") {
      std::fprintf(stderr, "bench_parse: read-back differs: %s\n",
                   aam::first_difference(doc, *r.document).c_str());
      return 1;
    }
  }

  const std::string dir = opt.keep_dir.empty()
                              ? (std::filesystem::temp_directory_path() /
                                 ("aamopt_bench_" + std::to_string(static_cast<long>(getpid()))))
                                    .string()
                              : opt.keep_dir;
  std::filesystem::create_directories(dir);
  const std::string text_path = dir + "/mesh.aam", obj_path = dir + "/mesh.obj";
  if (!write_file(text_path, text)) {
    std::fprintf(stderr, "bench_parse: cannot write %s\n", text_path.c_str());
    return 3;
  }
  if (!opt.keep_dir.empty()) write_file(dir + "/mesh_binary.aam", binary);

  auto time_read = [&](const std::string& bytes) {
    return [&bytes]() {
      auto start = Clock::now();
      aam::ReadResult r = aam::read_memory(bytes);
      double s = seconds_since(start);
      if (!r.ok() || r.document->triangle_count() == 0) std::abort();
      return s;
    };
  };
  std::vector<Row> rows;
  rows.push_back({"AAM text (memory)", text.size(), measure(opt.repeat, time_read(text))});
  rows.push_back({"AAM binary (memory)", binary.size(), measure(opt.repeat, time_read(binary))});
  // read_file and the validate process, alternately.
  const std::string aamopt = executable_dir() + "/aamopt";
  const bool have_aamopt = !opt.skip_process && ::access(aamopt.c_str(), X_OK) == 0;
  auto time_read_file = [&]() {
    auto start = Clock::now();
    aam::ReadResult r = aam::read_file(text_path);
    double s = seconds_since(start);
    if (!r.ok()) std::abort();
    return s;
  };
  auto time_validate = [&]() {
    auto start = Clock::now();
    const int code = run_quietly({aamopt, "validate", "-q", text_path});
    double s = seconds_since(start);
    if (code != 0) {
      std::fprintf(stderr, "bench_parse: %s validate exited with %d\n", aamopt.c_str(), code);
      std::exit(1);
    }
    return s;
  };
  Timing read_file_time, validate_time;
  if (have_aamopt)
    std::tie(read_file_time, validate_time) =
        aam::bench::measure_time_alternating(opt.repeat, time_read_file, time_validate);
  else
    read_file_time = measure(opt.repeat, time_read_file);
  rows.push_back({"AAM text (read_file)", text.size(), read_file_time});
  if (have_aamopt)
    rows.push_back({"aamopt validate (process)", text.size(), validate_time});
  else if (!opt.skip_process)
    std::printf("note: %s not found: no end-to-end row (build the aamopt target)\n", aamopt.c_str());

  size_t obj_bytes = 0;
  if (!opt.skip_obj) {
    {
      const std::string obj = to_obj(doc);
      obj_bytes = obj.size();
      if (!write_file(obj_path, obj)) {
        std::fprintf(stderr, "bench_parse: cannot write %s\n", obj_path.c_str());
        return 3;
      }
    }
    using ObjMesh = OpenMesh::TriMesh_ArrayKernelT<>;
    size_t faces = 0;
    rows.push_back({"OpenMesh OBJ (file)", obj_bytes, measure(opt.obj_repeat, [&]() {
                      auto mesh = std::make_unique<ObjMesh>();
                      mesh->request_vertex_texcoords2D();
                      mesh->request_halfedge_texcoords2D();
                      OpenMesh::IO::Options ropt =
                          OpenMesh::IO::Options::VertexTexCoord | OpenMesh::IO::Options::FaceTexCoord;
                      auto start = Clock::now();
                      bool ok = OpenMesh::IO::read_mesh(*mesh, obj_path, ropt);
                      double s = seconds_since(start);
                      if (!ok) std::abort();
                      faces = mesh->n_faces();
                      return s;
                    })});
    if (faces != triangles)
      std::printf("note: OpenMesh read %zu of %zu faces (it drops faces it cannot add)\n", faces, triangles);
  }

  std::printf("\n%-26s %10s %9s %9s %9s %9s\n", "reader", "MB", "best s", "median s", "MB/s", "Mtri/s");
  for (const Row& r : rows)
    print_row(r, triangles);
  std::printf("(MB = 10^6 bytes; best of %d runs", opt.repeat);
  if (!opt.skip_obj) std::printf(", %d for OBJ", opt.obj_repeat);
  std::printf("; one thread)\n");
  if (have_aamopt) {
    const double ratio = validate_time.best / read_file_time.best;
    const double mbs = double(text.size()) / 1e6 / validate_time.best;
    std::printf("\nend to end: aamopt validate takes %.2fx the time of read_file on the same file "
                "(goal <= 1.3x: %s); %.0f MB/s (goal >= 400 MB/s: %s)\n",
                ratio, ratio <= 1.3 ? "met" : "MISSED", mbs, mbs >= 400 ? "met" : "MISSED");
  }
  if (!opt.skip_obj) {
    const double obj = rows.back().time.best;
    std::printf("\nsame mesh, time ratio OpenMesh OBJ / AAM:  text %.1fx faster,  binary %.1fx faster  "
                "(text from file %.1fx)\n",
                obj / rows[0].time.best, obj / rows[1].time.best, obj / rows[2].time.best);
  }
  const double text_mbs = double(text.size()) / 1e6 / rows[0].time.best;
  const double bin_gbs = double(binary.size()) / 1e9 / rows[1].time.best;
  std::printf("goals: text >= 300 MB/s: %s (%.0f MB/s); binary >= 1.5 GB/s: %s (%.2f GB/s)\n",
              text_mbs >= 300 ? "met" : "MISSED", text_mbs, bin_gbs >= 1.5 ? "met" : "MISSED", bin_gbs);
  std::printf("load average at end: %s\n", load_average().c_str());

  if (opt.keep_dir.empty()) std::filesystem::remove_all(dir);
  return 0;
}
