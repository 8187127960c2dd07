// The filter session of `optimize` and `run` (see session.h).
#include "session.h"

#include "exit_codes.h"
#include "formats.h"
#include "input.h"
#include "measure_json.h"
#include "messages.h"
#include "output.h"

#include "host/filter_json.h"
#include "host/progress_bar.h"
#include "host/run.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cctype>
#include <cmath>

namespace aam::cli {

using Json = nlohmann::ordered_json;

OutputOptions add_output_options(CLI::App* app, OutputFlags& flags) {
  OutputOptions o;
  app->add_option("-o,--output", flags.out, "Output AAM file (omit with --in-place)");
  app->add_option(
      "--json", flags.report,
      "Write a JSON report (steps, parameters, outputs, the written file) to REPORT; - for stdout");
  CLI::Option* binary = app->add_flag("--binary", flags.binary, "Write binary AAM");
  CLI::Option* text = app->add_flag("--text", flags.text, "Write text AAM (the default)");
  binary->excludes(text);
  text->excludes(binary);
  o.eol = app->add_option("--eol", flags.eol, "Line ends of text output: crlf (default) or lf")
              ->check(CLI::IsMember({"crlf", "lf"}, CLI::ignore_case));
  o.precision =
      app->add_option("--precision", flags.precision,
                      "Decimals of every float, 0..20 (default: the shortest text that reads back to "
                      "the identical float)")
          ->check(CLI::Range(0, 20));
  app->add_flag("--in-place", flags.in_place, "Allow OUT to be IN (or omit -o): rewrite IN atomically");
  app->add_flag("-q,--quiet", flags.quiet,
                "No progress bar, no summary lines (warnings and errors still print)");
  return o;
}

void finish_output_flags(const OutputOptions& options, OutputFlags& flags) {
  flags.eol_given = options.eol->count() > 0;
  flags.precision_given = options.precision->count() > 0;
  for (char& c : flags.eol)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

const char* session_help() {
  return "OUT is always AAM: text with CR LF line ends unless --binary or --eol lf is given (as\n"
         "convert writes), whatever IN's encoding. It is written to a temporary file in OUT's\n"
         "directory and renamed over OUT, only once every step has succeeded; IN is never\n"
         "overwritten unless --in-place is given. One line per step goes to stdout\n"
         "(`weld: merged 12 vertices, ...`), then `IN -> OUT (...)`; a progress bar goes to stderr\n"
         "when it is a terminal. --json REPORT writes the steps, their parameters and outputs,\n"
         "and the written file as JSON (no timings: equal runs give equal reports), only when\n"
         "OUT was written. Ctrl-C stops the running step: nothing is written, exit 130.\n"
         "Exit 1 when IN is invalid or a step fails on it, 2 for a bad command line (also an\n"
         "unknown filter or parameter), 3 when IN cannot be read or OUT cannot be written.\n";
}

int usage_error(const std::string& command, const std::string& message) {
  fmt::print(stderr, "aamopt {}: error: {} (see aamopt {} --help)\n", command, message, command);
  return kExitUsage;
}

namespace {

std::string plural(size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

size_t texture_vertex_count(const Document& doc) {
  size_t n = 0;
  for (const Object& o : doc.objects)
    n += o.tex_coords.size();
  return n;
}

Json counts_json(const Document& doc) {
  Json j;
  j["object_count"] = doc.objects.size();
  j["vertex_count"] = doc.vertex_count();
  j["texture_vertex_count"] = texture_vertex_count(doc);
  j["triangle_count"] = doc.triangle_count();
  return j;
}

/// Progress bar plus the one summary line per step.
class SessionObserver : public host::ProgressBar {
public:
  SessionObserver(bool bar, bool summaries) : ProgressBar(stderr, bar), summaries_(summaries) {}
  void step_finished(size_t index, size_t count, const host::Step& step,
                     const FilterResult& result) override {
    ProgressBar::step_finished(index, count, step, result);
    if (summaries_ && result.status.ok()) {
      fmt::print("{}{}: {}\n", prefix_, step.info().id, result.summary.empty() ? "done" : result.summary);
      std::fflush(stdout);
    }
  }

  /// Put before each summary line ("lod1: " in a chain).
  void set_prefix(std::string prefix) { prefix_ = std::move(prefix); }

private:
  bool summaries_;
  std::string prefix_;
};

int exit_code_for(const Status& s) {
  switch (s.code) {
  case Status::Code::Ok: return kExitOk;
  case Status::Code::Cancelled: return kExitCancelled;
  case Status::Code::IoError: return kExitIoError;
  case Status::Code::InvalidInput:
  case Status::Code::Unsupported: return kExitInvalidInput;
  }
  return kExitInvalidInput;
}

} // namespace

namespace {

/// One file the session writes: OUT, or one level of a chain.
struct Output {
  std::string file;
  Document doc;
  std::vector<host::StepRun> steps; ///< the level's own steps (chains and --simplify only)
  std::string bytes;
  std::optional<measure::SurfaceDistance> measured; ///< --compare
  // Levels only:
  double ratio = 0;
  size_t target = 0;
};

/// The `error` output of a simplify run, if it reported one as a number.
std::optional<double> simplify_error(const std::vector<host::StepRun>& steps) {
  for (const host::StepRun& s : steps) {
    if (s.filter != kSimplifyFilter) continue;
    for (const FilterOutput& out : s.result.outputs)
      if (out.name == "error") {
        if (const double* d = std::get_if<double>(&out.value)) return *d;
        if (const int64_t* i = std::get_if<int64_t>(&out.value)) return static_cast<double>(*i);
      }
  }
  return std::nullopt;
}

Json compare_json(const measure::SurfaceDistance& d) {
  Json j;
  j["diagonal"] = json_number(d.diagonal);
  j["distance"] = distance_json(d);
  j["fraction"] = fraction_json(d);
  return j;
}

} // namespace

int run_session(const SessionRequest& request) {
  const std::string& cmd = request.command;
  OutputFlags o = request.flags;
  const std::string& in = request.in;
  const bool chain = request.lod && request.lod->ratios.size() > 1;

  // The command line first: nothing is read or written before it is sound.
  if (o.out.empty()) {
    if (chain)
      return usage_error(cmd, "-o OUT is missing: an LOD chain writes OUT_lod0.aam, OUT_lod1.aam, ... "
                              "(--in-place cannot rewrite IN with several files)");
    if (!o.in_place) return usage_error(cmd, "-o OUT is missing (give -o OUT, or --in-place to rewrite IN)");
    o.out = in;
  }
  if (std::optional<Format> f = format_from_path(o.out); f && *f != Format::Aam)
    return usage_error(cmd, fmt::format("{}: {} writes AAM; convert its output to {} with aamopt convert",
                                        o.out, cmd, format_name(*f)));
  std::vector<std::string> files;
  if (chain) {
    if (o.in_place)
      return usage_error(cmd, "--in-place cannot be used with an LOD chain: it writes new files (" +
                                  lod_file(o.out, 0) + ", ...), never IN");
    for (size_t level = 0; level < request.lod->ratios.size(); ++level) {
      files.push_back(lod_file(o.out, level));
      if (files.back() == in || same_file(in, files.back()))
        return usage_error(cmd,
                           fmt::format("{}: level {} of the chain would overwrite IN", files.back(), level));
    }
  } else {
    bool same = o.out == in || same_file(in, o.out);
    if (same && !o.in_place)
      return usage_error(cmd,
                         fmt::format("{}: IN and OUT are the same file; pass --in-place to rewrite it", in));
    if (!same && o.in_place)
      return usage_error(
          cmd,
          fmt::format("--in-place rewrites IN, but OUT ({}) is another file; drop -o or --in-place", o.out));
    files.push_back(o.out);
  }
  const bool report_to_stdout = o.report == "-";
  if (!o.report.empty() && !report_to_stdout) {
    if (o.report == in || same_file(in, o.report))
      return usage_error(cmd, fmt::format("--json {}: the report would overwrite IN", o.report));
    for (const std::string& f : files)
      if (o.report == f || same_file(f, o.report))
        return usage_error(cmd, fmt::format("--json {}: the report would overwrite {}", o.report,
                                            chain ? f : std::string("OUT")));
  }

  // Write options: command-line flags, else the pipeline's "output", else
  // the writer's defaults (text, CR LF, shortest exact numbers).
  WriteOptions w;
  w.encoding = o.binary ? Encoding::Binary
               : o.text ? Encoding::Text
                        : request.output.encoding.value_or(Encoding::Text);
  if (w.encoding == Encoding::Binary && o.eol_given)
    return usage_error(cmd, "--eol applies to text output only (binary AAM uses LF)");
  w.line_end = o.eol_given ? (o.eol == "lf" ? LineEnd::Lf : LineEnd::CrLf)
                           : request.output.line_end.value_or(LineEnd::CrLf);
  w.precision = o.precision_given ? o.precision : request.output.precision.value_or(-1);

  for (const std::string& f : files)
    if (Status s = check_output_path(f); !s.ok()) {
      print_status_error(f, s);
      return kExitIoError;
    }
  if (!o.report.empty() && !report_to_stdout)
    if (Status s = check_output_path(o.report); !s.ok()) {
      print_status_error(o.report, s);
      return kExitIoError;
    }

  LoadedAam loaded = load_aam(in, false);
  print_diagnostics(stderr, loaded.diagnostics);
  if (!loaded.document) return loaded.exit_code;
  Document doc = std::move(*loaded.document);
  Json input = Json{{"file", in}};
  input.update(counts_json(doc));
  std::optional<Document> original;
  if (request.compare) original = doc;

  const bool summaries = !o.quiet && !report_to_stdout;
  const std::string not_written = chain ? "nothing was written" : o.out + " was not written";
  host::install_interrupt_handler();
  SessionObserver observer(!o.quiet && host::stderr_is_terminal(), summaries);
  auto failed = [&](const host::RunResult& run) {
    observer.clear();
    print_error(in, fmt::format("{}; {}", run.status.message, not_written));
    return exit_code_for(run.status);
  };
  host::RunResult run = host::run_steps(doc, request.steps, &observer);
  if (!run.status.ok()) return failed(run);

  std::vector<Output> outputs;
  const size_t base_triangles = doc.triangle_count();
  if (!request.lod) {
    outputs.push_back(Output{files[0], std::move(doc), {}, {}, {}, 0, 0});
  } else {
    // Each level from the previous one's simplified document, before the
    // finishing steps (normals and split are recomputed per level).
    for (size_t level = 0; level < request.lod->ratios.size(); ++level) {
      Output out;
      out.file = files[level];
      out.ratio = request.lod->ratios[level];
      out.target = lod_target(out.ratio, base_triangles);
      host::Step simplify;
      if (std::string problem = lod_step(request.lod->simplify, out.target, doc.triangle_count(), &simplify);
          !problem.empty())
        return usage_error(cmd, "--simplify: " + problem);
      observer.set_prefix(chain ? fmt::format("lod{}: ", level) : std::string());
      host::RunResult simplified = host::run_steps(doc, {simplify}, &observer);
      out.steps = std::move(simplified.steps);
      if (!simplified.status.ok()) return failed(simplified);
      out.doc = doc;
      host::RunResult finished = host::run_steps(out.doc, request.lod->finish, &observer);
      out.steps.insert(out.steps.end(), finished.steps.begin(), finished.steps.end());
      if (!finished.status.ok()) return failed(finished);
      outputs.push_back(std::move(out));
    }
  }
  observer.clear();
  if (host::interrupt_requested()) {
    print_error(in, "cancelled; " + not_written);
    return kExitCancelled;
  }

  // run_steps checked every document after every step. Measure (before
  // writing, so that a failure writes nothing), then write them all.
  if (original) {
    const measure::TriangleSoup from = measure::soup_from_document(*original);
    for (Output& out : outputs) {
      measure::DistanceResult m = measure::surface_distance(from, measure::soup_from_document(out.doc));
      if (!m.status.ok()) {
        print_error(out.file, fmt::format("--compare: {}; {}", m.status.message, not_written));
        return kExitInvalidInput;
      }
      out.measured = m.distance;
      // note: measuring takes seconds per level; Ctrl-C must still win.
      if (host::interrupt_requested()) {
        print_error(in, "cancelled; " + not_written);
        return kExitCancelled;
      }
    }
  }
  for (Output& out : outputs)
    out.bytes = write_string(out.doc, w);
  // Every file to a temporary first, then all renamed: a failed write (disk
  // full) leaves none of the levels, not the first few.
  std::vector<std::string> temporaries;
  auto discard = [&] {
    for (const std::string& t : temporaries)
      ::unlink(t.c_str());
  };
  for (const Output& out : outputs) {
    std::string tmp;
    if (Status s = write_temporary(out.file, out.bytes, &tmp); !s.ok()) {
      discard();
      print_status_error(out.file, s);
      return kExitIoError;
    }
    temporaries.push_back(std::move(tmp));
  }
  if (host::interrupt_requested()) {
    discard();
    print_error(in, "cancelled; " + not_written);
    return kExitCancelled;
  }
  for (size_t i = 0; i < outputs.size(); ++i)
    if (Status s = rename_temporary(temporaries[i], outputs[i].file); !s.ok()) {
      for (size_t j = i + 1; j < outputs.size(); ++j)
        ::unlink(temporaries[j].c_str());
      print_status_error(outputs[i].file, s);
      return kExitIoError;
    }
  const std::string encoding =
      w.encoding == Encoding::Binary ? "binary" : fmt::format("text, {}", line_end_name(w.line_end));
  if (summaries) {
    for (size_t i = 0; i < outputs.size(); ++i) {
      const Output& out = outputs[i];
      fmt::print("{} -> {} (AAM {}): {}, {}, {}\n", in, out.file, encoding,
                 plural(out.doc.objects.size(), "object", "objects"),
                 plural(out.doc.vertex_count(), "vertex", "vertices"),
                 plural(out.doc.triangle_count(), "triangle", "triangles"));
      if (request.lod) {
        std::optional<double> error = simplify_error(out.steps);
        fmt::print("lod{}: {} of {} triangles ({:.4g} %, target {}), simplify error {}\n", i,
                   out.doc.triangle_count(), base_triangles,
                   base_triangles ? 100.0 * double(out.doc.triangle_count()) / double(base_triangles) : 0.0,
                   out.target, error ? fmt::format("{:.4g}", *error) : std::string("not reported"));
      }
      if (out.measured) {
        const measure::SurfaceDistance& d = *out.measured;
        const measure::Distances f = d.fraction(d.symmetric);
        fmt::print("compare {} {}: Hausdorff {:.4g} ({:.3g} of the diagonal), mean {:.4g} ({:.3g}), "
                   "RMS {:.4g} ({:.3g})\n",
                   in, out.file, d.symmetric.hausdorff, f.hausdorff, d.symmetric.mean, f.mean,
                   d.symmetric.rms, f.rms);
      }
    }
  }

  if (!o.report.empty()) {
    auto output_json = [&](const Output& out) {
      Json j{{"file", out.file},
             {"encoding", encoding_name(w.encoding)},
             {"line_end", w.encoding == Encoding::Binary ? Json(nullptr) : Json(line_end_name(w.line_end))},
             {"precision",
              w.precision < 0 || w.encoding == Encoding::Binary ? Json(nullptr) : Json(w.precision)},
             {"bytes", out.bytes.size()}};
      j.update(counts_json(out.doc));
      j["compare"] = out.measured ? compare_json(*out.measured) : Json(nullptr);
      return j;
    };
    Json report;
    report["schema"] = "aamopt-report/1";
    report["command"] = cmd;
    report["pipeline"] = request.pipeline.empty() ? Json(nullptr) : Json(request.pipeline);
    report["input"] = std::move(input);
    Json steps = Json::array();
    for (const host::StepRun& s : run.steps)
      steps.push_back(host::step_run_json(s));
    report["steps"] = std::move(steps);
    if (request.lod) {
      Json levels = Json::array();
      for (size_t i = 0; i < outputs.size(); ++i) {
        const Output& out = outputs[i];
        Json level;
        level["level"] = i;
        level["ratio"] = out.ratio;
        level["target_triangles"] = out.target;
        level["triangle_count"] = out.doc.triangle_count();
        std::optional<double> error = simplify_error(out.steps);
        level["error"] = error ? json_number(*error) : Json(nullptr);
        Json level_steps = Json::array();
        for (const host::StepRun& s : out.steps)
          level_steps.push_back(host::step_run_json(s));
        level["steps"] = std::move(level_steps);
        level["output"] = output_json(out);
        levels.push_back(std::move(level));
      }
      report["levels"] = std::move(levels);
    } else {
      report["levels"] = nullptr;
    }
    report["output"] = outputs.size() == 1 ? output_json(outputs[0]) : Json(nullptr);
    std::string text = report.dump(2) + "\n";
    if (report_to_stdout) {
      fmt::print("{}", text);
    } else if (Status s = write_bytes_atomic(o.report, text); !s.ok()) {
      print_status_error(o.report, s);
      return kExitIoError;
    }
  }
  return kExitOk;
}

} // namespace aam::cli
