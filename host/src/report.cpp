// The run report (see report.h).
#include <aam/host/filter_json.h>
#include <aam/host/json_values.h>
#include <aam/host/report.h>

namespace aam::host {

using Json = nlohmann::ordered_json;

Json counts_json(const Document& doc) {
  Json j;
  j["object_count"] = doc.objects.size();
  j["vertex_count"] = doc.vertex_count();
  j["texture_vertex_count"] = texture_vertex_count(doc);
  j["triangle_count"] = doc.triangle_count();
  return j;
}

namespace {

Json steps_json(const std::vector<StepRun>& steps) {
  Json out = Json::array();
  for (const StepRun& s : steps)
    out.push_back(step_run_json(s));
  return out;
}

Json file_json(const WriteOptions& w, const PlanOutput& out, const WrittenFile& file) {
  const Document& doc = out.doc;
  const bool binary = w.encoding == Encoding::Binary;
  Json j{{"file", file.file},
         {"encoding", encoding_name(w.encoding)},
         {"line_end", binary ? Json(nullptr) : Json(line_end_name(w.line_end))},
         {"precision", w.precision < 0 || binary ? Json(nullptr) : Json(w.precision)},
         {"bytes", file.bytes}};
  j.update(counts_json(doc));
  j["compare"] = file.compare;
  Json extra = Json::array();
  for (size_t i = 0; i < out.files.size() && i < file.extra_files.size(); ++i)
    extra.push_back(Json{{"file", file.extra_files[i]}, {"bytes", out.files[i].bytes.size()}});
  j["files"] = std::move(extra);
  return j;
}

} // namespace

Json report_json(const RunReport& run, const Plan& plan, const PlanResult& result,
                 const std::vector<WrittenFile>& files) {
  Json report;
  report["schema"] = kReportSchema;
  report["command"] = run.command;
  report["pipeline"] = run.pipeline.empty() ? Json(nullptr) : Json(run.pipeline);
  Json input{{"file", run.input}};
  input.update(run.input_counts);
  report["input"] = std::move(input);
  report["steps"] = steps_json(result.steps);
  if (plan.lod) {
    const std::string& reducer = plan.lod->reduce.info().id;
    Json levels = Json::array();
    for (size_t i = 0; i < result.outputs.size(); ++i) {
      const PlanOutput& out = result.outputs[i];
      Json level;
      level["level"] = out.level;
      level["ratio"] = out.ratio;
      level["target_triangles"] = out.target;
      level["triangle_count"] = out.doc.triangle_count();
      const std::optional<double> error = reported_error(out.steps, reducer);
      level["error"] = error ? json_number(*error) : Json(nullptr);
      level["missed_target"] = out.missed;
      level["limit"] = out.missed && !out.limit.empty() ? Json(out.limit) : Json(nullptr);
      level["steps"] = steps_json(out.steps);
      level["output"] = file_json(run.write, out, files[i]);
      levels.push_back(std::move(level));
    }
    report["levels"] = std::move(levels);
  } else {
    report["levels"] = nullptr;
  }
  report["output"] =
      result.outputs.size() == 1 ? file_json(run.write, result.outputs[0], files[0]) : Json(nullptr);
  return report;
}

} // namespace aam::host
