// The filter session of `optimize` and `run` (see session.h).
#include "session.h"

#include "exit_codes.h"
#include "input.h"
#include "measure_json.h"
#include "messages.h"
#include "output.h"
#include "progress_bar.h"
#include "text.h"

#include <aam/host/json_values.h>
#include <aam/host/plan.h>
#include <aam/host/report.h>
#include <aam/host/run.h>
#include <aam/mesh_formats.h>

#include "surface_distance.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <optional>

#include <filesystem>

namespace fs = std::filesystem;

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
  app->add_flag("--lenient", flags.lenient,
                "OBJ, PLY, OFF input: drop invalid faces (counted in a warning) instead of failing");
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
  return "OUT is always AAM, written as IN was (a binary file stays binary, text keeps its line\n"
         "ends) unless --binary or --text says otherwise; --eol and --precision ask for text. It\n"
         "is written to a temporary file in OUT's directory and renamed over OUT, only once every\n"
         "step has succeeded; IN is never overwritten unless --in-place is given. One line per\n"
         "step goes to stdout, then `IN -> OUT (...)`; a progress bar goes to stderr when it is a\n"
         "terminal. Ctrl-C stops the running step: nothing is written, exit 130.\n"
         "Exit 1 when IN is invalid or a step fails on it, 2 for a bad command line (also an\n"
         "unknown filter or parameter), 3 when IN cannot be read or OUT cannot be written.\n";
}

const char* report_help() {
  return "--json REPORT writes the steps, their parameters and outputs, and the written files as\n"
         "JSON (aamopt-report/1; no timings: equal runs give equal reports), only when OUT was\n"
         "written.\n";
}

int usage_error(const std::string& command, const std::string& message) {
  fmt::print(stderr, "aamopt {}: error: {} (see aamopt {} --help)\n", command, message, command);
  return kExitUsage;
}

namespace {

/// Where and how the session writes: decided from the command line before
/// anything is read.
struct Targets {
  std::vector<std::string> files; ///< OUT, or one file per level of a chain
  bool chain = false;             ///< several levels: files named by lod_file
  std::string report;             ///< --json REPORT; "-" = stdout; "" = none
  /// Chosen on the command line or in the pipeline; unset: as IN is.
  std::optional<Encoding> encoding;
  std::optional<LineEnd> line_end;
  WriteOptions write; ///< complete once IN is read (output_encoding)
};

/// The encoding and line ends of the outputs: as chosen, else as IN was
/// read (a binary asset stays binary, CR LF text stays CR LF).
void output_encoding(const Document& in, Targets* targets) {
  WriteOptions& w = targets->write;
  w.encoding = targets->encoding.value_or(in.encoding);
  const LineEnd read = in.encoding == Encoding::Text ? in.line_end : LineEnd::CrLf;
  w.line_end = targets->line_end.value_or(read);
}

/// Checks -o, --in-place, --json and the write flags against IN; fills
/// `targets` or returns the exit code of the first problem (printed).
int plan_targets(const SessionRequest& request, Targets* targets) {
  const std::string& cmd = request.command;
  const std::string& in = request.in;
  OutputFlags o = request.flags;
  const bool chain = request.plan.lod && request.plan.lod->ratios.size() > 1;
  targets->chain = chain;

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
  if (chain) {
    if (o.in_place)
      return usage_error(cmd, "--in-place cannot be used with an LOD chain: it writes new files (" +
                                  host::lod_file(o.out, 0) + ", ...), never IN");
    for (size_t level = 0; level < request.plan.lod->ratios.size(); ++level) {
      targets->files.push_back(host::lod_file(o.out, level));
      if (targets->files.back() == in || same_file(in, targets->files.back()))
        return usage_error(
            cmd, fmt::format("{}: level {} of the chain would overwrite IN", targets->files.back(), level));
    }
  } else {
    const bool same = o.out == in || same_file(in, o.out);
    if (same && !o.in_place)
      return usage_error(cmd,
                         fmt::format("{}: IN and OUT are the same file; pass --in-place to rewrite it", in));
    if (!same && o.in_place)
      return usage_error(
          cmd,
          fmt::format("--in-place rewrites IN, but OUT ({}) is another file; drop -o or --in-place", o.out));
    targets->files.push_back(o.out);
  }
  targets->report = o.report;
  const bool report_file = !o.report.empty() && o.report != "-";
  if (report_file) {
    if (o.report == in || same_file(in, o.report))
      return usage_error(cmd, fmt::format("--json {}: the report would overwrite IN", o.report));
    for (const std::string& f : targets->files)
      if (o.report == f || same_file(f, o.report))
        return usage_error(cmd, fmt::format("--json {}: the report would overwrite {}", o.report,
                                            chain ? f : std::string("OUT")));
  }

  // Write options: command-line flags, else the pipeline's "output", else
  // the input's own encoding and line ends (filled in by output_encoding
  // once IN is read), with the shortest exact numbers. --eol, --precision
  // and a pipeline's line_end or precision ask for text.
  WriteOptions& w = targets->write;
  const bool wants_text = o.eol_given || o.precision_given || request.output.line_end.has_value() ||
                          request.output.precision.has_value();
  if (o.binary && (o.eol_given || o.precision_given))
    return usage_error(cmd,
                       fmt::format("{} applies to text output only (binary AAM uses LF and exact floats)",
                                   o.eol_given ? "--eol" : "--precision"));
  if (o.binary)
    targets->encoding = Encoding::Binary;
  else if (o.text || (wants_text && !(request.output.encoding == Encoding::Binary)))
    targets->encoding = Encoding::Text;
  else
    targets->encoding = request.output.encoding;
  if (o.eol_given)
    targets->line_end = o.eol == "lf" ? LineEnd::Lf : LineEnd::CrLf;
  else
    targets->line_end = request.output.line_end;
  w.precision = o.precision_given ? o.precision : request.output.precision.value_or(-1);

  std::vector<std::string> checked = targets->files;
  if (report_file) checked.push_back(o.report);
  for (const std::string& f : checked)
    if (Status s = check_output_path(f); !s.ok()) {
      print_status_error(f, s);
      return kExitIoError;
    }
  return kExitOk;
}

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

/// Progress bar plus the one summary line per step, prefixed by the level
/// in a chain of several ("lod1: weld: ...").
class SessionObserver : public ProgressBar {
public:
  SessionObserver(bool bar, bool summaries) : ProgressBar(stderr, bar), summaries_(summaries) {}
  void step_started(size_t index, size_t count, const host::Step& step) override {
    ProgressBar::step_started(index, count, step);
    step_ = step.info().id;
    open_phase("", 0, "");
  }
  void step_phase(std::string_view name, double from, double to, uint64_t units,
                  std::string_view unit) override {
    ProgressBar::step_phase(name, from, to, units, unit);
    open_phase(std::string(name), units, std::string(unit));
  }
  void step_finished(size_t index, size_t count, const host::Step& step,
                     const FilterResult& result) override {
    close_phase();
    ProgressBar::step_finished(index, count, step, result);
    if (summaries_ && result.status.ok()) {
      fmt::print("{}{}: {}\n", prefix_, step.info().id, result.summary.empty() ? "done" : result.summary);
      std::fflush(stdout);
    }
  }
  void level_started(size_t level, size_t count) override {
    prefix_ = count > 1 ? fmt::format("lod{}: ", level) : std::string();
  }

  /// The phases of every step that ran, with their times (a step's work
  /// before its first phase is a phase named "", left out when it took no
  /// measurable time).
  const std::vector<PhaseTime>& phases() const { return phases_; }

private:
  using Clock = std::chrono::steady_clock;
  void open_phase(std::string name, uint64_t units, std::string unit) {
    close_phase();
    phases_.push_back({step_, std::move(name), 0, units, std::move(unit)});
    started_ = Clock::now();
    open_ = true;
  }
  void close_phase() {
    if (!open_) return;
    phases_.back().seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    if (phases_.back().phase.empty() && phases_.back().seconds < 1e-3) phases_.pop_back();
    open_ = false;
  }

  bool summaries_;
  std::string prefix_;
  std::string step_;
  std::vector<PhaseTime> phases_;
  Clock::time_point started_{};
  bool open_ = false;
};

/// A level that ended more than 10 % above its target is a warning on
/// stderr with what held it (an error with --strict-targets). Returns an
/// ExitCode.
int report_missed_targets(const SessionRequest& request, const host::PlanResult& result,
                          const std::string& not_written) {
  bool missed = false;
  for (const host::PlanOutput& out : result.outputs) {
    if (!out.missed) continue;
    missed = true;
    const size_t n = out.doc.triangle_count();
    const std::string message =
        fmt::format("lod{}: {} triangles, {:.0f} % above its target of {}{}{}", out.level, n,
                    100.0 * (double(n) - double(out.target)) / double(out.target), out.target,
                    out.limit.empty() ? "" : ": ", out.limit);
    if (request.strict_targets)
      print_error(request.in, message + " (--strict-targets); " + not_written);
    else
      fmt::print(stderr, "{}: warning: {}\n", request.in, message);
  }
  return missed && request.strict_targets ? kExitInvalidInput : kExitOk;
}

/// `--compare`: each output measured against IN, before anything is
/// written (a failure writes nothing). Returns an ExitCode.
int measure_outputs(const Document& original, const host::PlanResult& result, const Targets& targets,
                    measure::DistanceOptions options, const std::string& in, const std::string& not_written,
                    SessionObserver& observer,
                    std::vector<std::optional<measure::SurfaceDistance>>* measured) {
  const measure::TriangleSoup from = measure::soup_from_document(original);
  options.diagonal = document_diagonal(original);
  for (size_t i = 0; i < result.outputs.size(); ++i) {
    observer.show("[compare " + std::to_string(i + 1) + "/" + std::to_string(result.outputs.size()) + "] " +
                  targets.files[i]);
    measure::DistanceResult m =
        measure::surface_distance(from, measure::soup_from_document(result.outputs[i].doc), options);
    if (!m.status.ok()) {
      observer.clear();
      print_error(targets.files[i], fmt::format("--compare: {}; {}", m.status.message, not_written));
      return kExitInvalidInput;
    }
    observer.clear();
    measured->push_back(m.distance);
    // note: measuring takes seconds per level; Ctrl-C must still win.
    if (host::interrupt_requested()) {
      print_error(in, "cancelled; " + not_written);
      return kExitCancelled;
    }
  }
  return kExitOk;
}

void print_outputs(const SessionRequest& request, const Targets& targets, const host::PlanResult& result,
                   const std::vector<std::optional<measure::SurfaceDistance>>& measured,
                   const std::vector<std::vector<std::string>>& extra) {
  const WriteOptions& w = targets.write;
  const std::string encoding =
      w.encoding == Encoding::Binary ? "binary" : fmt::format("text, {}", line_end_name(w.line_end));
  for (size_t i = 0; i < result.outputs.size(); ++i) {
    const host::PlanOutput& out = result.outputs[i];
    fmt::print("{} -> {} (AAM {}): {}, {}, {}\n", request.in, targets.files[i], encoding,
               plural(out.doc.objects.size(), "object", "objects"),
               plural(out.doc.vertex_count(), "vertex", "vertices"),
               plural(out.doc.triangle_count(), "triangle", "triangles"));
    if (i < extra.size() && !extra[i].empty())
      fmt::print("{} also wrote: {}\n", targets.files[i], join(extra[i]));
    if (request.plan.lod) {
      const size_t base = result.chain_triangles;
      const std::optional<double> error = host::reported_error(out.steps, request.plan.lod->reduce.info().id);
      fmt::print("lod{}: {} of {} triangles ({:.4g} %, target {}), simplify error {}\n", i,
                 out.doc.triangle_count(), base,
                 base ? 100.0 * double(out.doc.triangle_count()) / double(base) : 0.0, out.target,
                 error ? fmt::format("{:.4g}", *error) : std::string("not reported"));
    }
    if (i < measured.size() && measured[i]) {
      const measure::SurfaceDistance& d = *measured[i];
      const measure::Distances f = d.fraction(d.symmetric);
      fmt::print("compare {} {}: Hausdorff {:.4g} ({:.3g} of the diagonal), mean {:.4g} ({:.3g}), "
                 "RMS {:.4g} ({:.3g})\n",
                 request.in, targets.files[i], d.symmetric.hausdorff, f.hausdorff, d.symmetric.mean, f.mean,
                 d.symmetric.rms, f.rms);
    }
  }
}

Json compare_json(const measure::SurfaceDistance& d) {
  Json j;
  j["diagonal"] = host::json_number(d.diagonal);
  j["distance"] = distance_json(d);
  j["fraction"] = fraction_json(d);
  return j;
}

} // namespace

int run_session(const SessionRequest& request) {
  const std::string& in = request.in;
  Targets targets;
  if (int code = plan_targets(request, &targets); code != kExitOk) return code;

  LoadedAam loaded = load_input(in, InputOptions{false, request.flags.lenient});
  print_diagnostics(stderr, loaded.diagnostics);
  if (!loaded.document) return loaded.exit_code;
  output_encoding(*loaded.document, &targets);
  host::RunReport report_of;
  report_of.command = request.command;
  report_of.pipeline = request.pipeline;
  report_of.input = in;
  report_of.input_counts = host::counts_json(*loaded.document);
  report_of.write = targets.write;
  std::optional<Document> original;
  if (request.compare) original = *loaded.document;

  const bool report_to_stdout = targets.report == "-";
  const bool summaries = !request.flags.quiet && !report_to_stdout;
  const std::string not_written =
      targets.chain ? "nothing was written" : targets.files[0] + " was not written";
  host::install_interrupt_handler();
  SessionObserver observer(!request.flags.quiet && stderr_is_terminal(), summaries);
  // note: files a filter makes (lightmap pages) are named after OUT's stem.
  host::Plan plan = request.plan;
  plan.output_name =
      fs::path(request.plan.lod && request.plan.lod->ratios.size() > 1 ? request.flags.out : targets.files[0])
          .stem()
          .string();
  // and the textures IN's materials name are looked up beside IN.
  plan.input_dir = fs::path(in).parent_path().string();
  if (plan.input_dir.empty()) plan.input_dir = ".";
  host::PlanResult result = host::run_plan(std::move(*loaded.document), plan, &observer);
  observer.clear();
  if (!result.status.ok()) {
    print_error(in, fmt::format("{}; {}", result.status.message, not_written));
    return exit_code_for(result.status);
  }
  if (host::interrupt_requested()) {
    print_error(in, "cancelled; " + not_written);
    return kExitCancelled;
  }
  if (int code = report_missed_targets(request, result, not_written); code != kExitOk) return code;

  // run_steps checked every document after every step; measure, then write.
  std::vector<std::optional<measure::SurfaceDistance>> measured;
  if (original)
    if (int code = measure_outputs(*original, result, targets, *request.compare, in, not_written, observer,
                                   &measured);
        code != kExitOk)
      return code;
  std::vector<std::string> bytes;
  for (const host::PlanOutput& out : result.outputs)
    bytes.push_back(write_string(out.doc, targets.write));
  // Where each output's own files go: beside it. Levels share the files of
  // the steps before the chain, which are written once.
  std::vector<std::vector<std::string>> extra(result.outputs.size());
  std::vector<FileToWrite> files;
  for (size_t i = 0; i < bytes.size(); ++i)
    files.push_back({targets.files[i], bytes[i]});
  for (size_t i = 0; i < result.outputs.size(); ++i)
    for (const FilterFile& f : result.outputs[i].files) {
      const std::string path = (fs::path(targets.files[i]).parent_path() / f.name).string();
      extra[i].push_back(path);
      auto same =
          std::find_if(files.begin(), files.end(), [&](const FileToWrite& w) { return w.path == path; });
      if (same != files.end()) {
        if (same->bytes != f.bytes || same - files.begin() < static_cast<std::ptrdiff_t>(bytes.size())) {
          print_error(path, "two outputs of this run would be written to this file; " + not_written);
          return kExitInvalidInput;
        }
        continue;
      }
      if (path == in || same_file(in, path) || path == targets.report || same_file(targets.report, path)) {
        print_error(path, "a file the run makes would overwrite IN or the report; " + not_written);
        return kExitInvalidInput;
      }
      if (Status s = check_output_path(path); !s.ok()) {
        print_status_error(path, s);
        return kExitIoError;
      }
      files.push_back({path, f.bytes});
    }
  // The report is made before anything is written and a report file goes
  // with the outputs, all or none: an exit code never says failure for a
  // run whose OUT was replaced.
  std::string report;
  if (!targets.report.empty()) {
    std::vector<host::WrittenFile> written;
    for (size_t i = 0; i < bytes.size(); ++i)
      written.push_back({targets.files[i], bytes[i].size(),
                         i < measured.size() && measured[i] ? compare_json(*measured[i]) : Json(nullptr),
                         extra[i]});
    Json generic = host::report_json(report_of, plan, result, written);
    if (request.report_shape) generic = request.report_shape(std::move(generic), observer.phases());
    report = host::json_text(generic) + "\n";
  }
  if (!targets.report.empty() && !report_to_stdout) files.push_back({targets.report, report});
  size_t failed = 0;
  if (Status s = write_files_atomic(
          files, [] { return !host::interrupt_requested(); }, &failed);
      !s.ok()) {
    if (s.code == Status::Code::Cancelled) {
      print_error(in, "cancelled; " + not_written);
      return kExitCancelled;
    }
    print_status_error(files[failed].path, s);
    return kExitIoError;
  }
  if (summaries) print_outputs(request, targets, result, measured, extra);
  if (report_to_stdout) fmt::print("{}", report);
  return kExitOk;
}

} // namespace aam::cli
