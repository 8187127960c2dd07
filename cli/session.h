// A filter session, shared by `optimize` and `run` (glTF-Transform's
// Session): check the command line, read IN, run the plan through the host
// (steps, and an LOD chain when there is one), measure when asked, write
// every output atomically, print one summary line per step and write the
// report. The commands only decide what the plan is.
#pragma once

#include <aam/host/pipeline.h>

#include "surface_distance.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace aam::cli {

/// The output options of `optimize` and `run`, as `convert` has them.
struct OutputFlags {
  std::string out;    ///< -o OUT
  std::string report; ///< --json REPORT ("-" = stdout)
  bool binary = false;
  bool text = false;
  std::string eol = "crlf";
  int precision = -1;
  bool in_place = false;
  bool quiet = false;
  bool lenient = false; ///< --lenient: an OBJ, PLY or OFF IN drops invalid faces (a warning)
  // Which of the above were given (filled from the CLI11 counts before run).
  bool eol_given = false, precision_given = false;
};

/// The options added by add_output_options, for filling the *_given flags.
struct OutputOptions {
  CLI::Option* eol = nullptr;
  CLI::Option* precision = nullptr;
};

/// Adds -o, --json, --binary, --text, --eol, --precision, --in-place, -q,
/// --lenient.
OutputOptions add_output_options(CLI::App* app, OutputFlags& flags);

/// Copies the counts of `options` into `flags` and lower-cases --eol.
void finish_output_flags(const OutputOptions& options, OutputFlags& flags);

/// The help paragraph shared by the commands that run a session: output,
/// in-place, progress, Ctrl-C, exit codes.
const char* session_help();

/// The help sentence on the generic report (optimize, run; bake has its own).
const char* report_help();

/// How long a phase of a step took (Progress::phase), measured by the
/// session for people. Times vary from run to run: a report that holds
/// them is not one to cache (the generic report holds none).
struct PhaseTime {
  std::string step;  ///< the filter id
  std::string phase; ///< "" for the step's work before its first phase
  double seconds = 0;
  uint64_t units = 0; ///< as the filter declared them (0: none)
  std::string unit;
};

/// Makes the report file's JSON from the generic one (aamopt-report/1) and
/// the phases' times.
using ReportShape = std::function<nlohmann::ordered_json(nlohmann::ordered_json generic,
                                                         const std::vector<PhaseTime>& phases)>;

struct SessionRequest {
  std::string command; ///< "optimize" or "run", for messages and the report
  std::string in;
  OutputFlags flags;
  /// The steps, and the LOD chain: with several ratios it writes the files
  /// host::lod_file(OUT, level); with one, OUT itself.
  host::Plan plan;
  host::OutputSettings output; ///< a pipeline's "output" (command-line flags win)
  std::string pipeline;        ///< the pipeline file, "" for optimize
  /// `--compare`: measure each written file against IN (aam_measure) with
  /// these options and report the distances; nothing: no measuring.
  std::optional<measure::DistanceOptions> compare;
  /// `--strict-targets`: a level of the chain more than 10 % above its
  /// target fails the run (exit 1, nothing written) instead of a warning.
  bool strict_targets = false;
  /// A command's own report (`bake`'s aamopt-bake/1); empty: the generic one.
  ReportShape report_shape;
};

/// Runs the session; returns an ExitCode (exit_codes.h).
int run_session(const SessionRequest& request);

/// Prints `aamopt COMMAND: error: MESSAGE (see aamopt COMMAND --help)` and
/// returns kExitUsage.
int usage_error(const std::string& command, const std::string& message);

} // namespace aam::cli
