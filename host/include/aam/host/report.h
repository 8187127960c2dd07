// The report of a run (`--json REPORT` of `optimize` and `run`, schema
// aamopt-report/1, documented key by key in docs/cli.md): what went in, the
// steps with their parameters and outputs, the LOD levels, the files written.
// No timings and no environment, so equal runs give byte-identical reports
// that a build system can cache.
#pragma once

#include <aam/host/plan.h>

#include <aam/aamio.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace aam::host {

/// The `schema` value of reports.
inline constexpr const char* kReportSchema = "aamopt-report/1";

/// {"object_count", "vertex_count", "texture_vertex_count", "triangle_count"}.
nlohmann::ordered_json counts_json(const Document& doc);

/// What the caller knows about the run beyond the plan's result.
struct RunReport {
  std::string command;                 ///< "optimize", "run", ...
  std::string pipeline;                ///< the pipeline file; "" for none (null in the report)
  std::string input;                   ///< IN
  nlohmann::ordered_json input_counts; ///< counts_json of IN as read
  WriteOptions write;                  ///< how every file was written
};

/// One file written: PlanResult::outputs[i] went to files[i].
struct WrittenFile {
  std::string file;
  size_t bytes = 0;
  /// The measured distance to IN (`--compare`), or null.
  nlohmann::ordered_json compare;
  /// The paths the output's filter files (PlanOutput::files) were written
  /// to, in the same order.
  std::vector<std::string> extra_files;
};

/// The whole report. Must: files.size() == result.outputs.size() and the
/// result is ok.
nlohmann::ordered_json report_json(const RunReport& run, const Plan& plan, const PlanResult& result,
                                   const std::vector<WrittenFile>& files);

} // namespace aam::host
