// The filter session of `optimize` and `run` (see session.h).
#include "session.h"

#include "exit_codes.h"
#include "formats.h"
#include "input.h"
#include "messages.h"
#include "output.h"

#include "host/filter_json.h"
#include "host/progress_bar.h"
#include "host/run.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cctype>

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
      fmt::print("{}: {}\n", step.info().id, result.summary.empty() ? "done" : result.summary);
      std::fflush(stdout);
    }
  }

private:
  bool summaries_;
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

int run_session(const SessionRequest& request) {
  const std::string& cmd = request.command;
  OutputFlags o = request.flags;
  const std::string& in = request.in;

  // The command line first: nothing is read or written before it is sound.
  if (o.out.empty()) {
    if (!o.in_place) return usage_error(cmd, "-o OUT is missing (give -o OUT, or --in-place to rewrite IN)");
    o.out = in;
  }
  if (std::optional<Format> f = format_from_path(o.out); f && *f != Format::Aam)
    return usage_error(cmd, fmt::format("{}: {} writes AAM; convert its output to {} with aamopt convert",
                                        o.out, cmd, format_name(*f)));
  bool same = o.out == in || same_file(in, o.out);
  if (same && !o.in_place)
    return usage_error(cmd,
                       fmt::format("{}: IN and OUT are the same file; pass --in-place to rewrite it", in));
  if (!same && o.in_place)
    return usage_error(
        cmd,
        fmt::format("--in-place rewrites IN, but OUT ({}) is another file; drop -o or --in-place", o.out));
  const bool report_to_stdout = o.report == "-";
  if (!o.report.empty() && !report_to_stdout) {
    if (o.report == in || same_file(in, o.report))
      return usage_error(cmd, fmt::format("--json {}: the report would overwrite IN", o.report));
    if (o.report == o.out || same_file(o.out, o.report))
      return usage_error(cmd, fmt::format("--json {}: the report would overwrite OUT", o.report));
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

  if (Status s = check_output_path(o.out); !s.ok()) {
    print_status_error(o.out, s);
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

  const bool summaries = !o.quiet && !report_to_stdout;
  host::install_interrupt_handler();
  SessionObserver observer(!o.quiet && host::stderr_is_terminal(), summaries);
  host::RunResult run = host::run_steps(doc, request.steps, &observer);
  observer.clear();
  if (!run.status.ok()) {
    print_error(in, fmt::format("{}; {} was not written", run.status.message, o.out));
    return exit_code_for(run.status);
  }
  if (host::interrupt_requested()) {
    print_error(in, fmt::format("cancelled; {} was not written", o.out));
    return kExitCancelled;
  }

  // run_steps checked the document after every step; write it.
  std::string bytes = write_string(doc, w);
  if (Status s = write_bytes_atomic(o.out, bytes); !s.ok()) {
    print_status_error(o.out, s);
    return kExitIoError;
  }
  const std::string encoding =
      w.encoding == Encoding::Binary ? "binary" : fmt::format("text, {}", line_end_name(w.line_end));
  if (summaries)
    fmt::print("{} -> {} (AAM {}): {}, {}, {}\n", in, o.out, encoding,
               plural(doc.objects.size(), "object", "objects"),
               plural(doc.vertex_count(), "vertex", "vertices"),
               plural(doc.triangle_count(), "triangle", "triangles"));

  if (!o.report.empty()) {
    Json report;
    report["schema"] = "aamopt-report/1";
    report["command"] = cmd;
    report["pipeline"] = request.pipeline.empty() ? Json(nullptr) : Json(request.pipeline);
    report["input"] = std::move(input);
    Json steps = Json::array();
    for (const host::StepRun& s : run.steps)
      steps.push_back(host::step_run_json(s));
    report["steps"] = std::move(steps);
    Json output{
        {"file", o.out},
        {"encoding", encoding_name(w.encoding)},
        {"line_end", w.encoding == Encoding::Binary ? Json(nullptr) : Json(line_end_name(w.line_end))},
        {"precision", w.precision < 0 || w.encoding == Encoding::Binary ? Json(nullptr) : Json(w.precision)},
        {"bytes", bytes.size()}};
    output.update(counts_json(doc));
    report["output"] = std::move(output);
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
