// Filters and runs as JSON (see filter_json.h).
#include <aam/host/filter_json.h>
#include <aam/host/json_values.h>

#include <cmath>

namespace aam::host {

using Json = nlohmann::ordered_json;

namespace {

Json bound_json(const ParamSpec& p, double bound) {
  if (std::isinf(bound)) return nullptr;
  if (p.type == ParamType::Int) return static_cast<int64_t>(bound);
  if (p.type == ParamType::Float || p.type == ParamType::Percentage) return bound;
  return nullptr;
}

const char* status_name(const Status& s) {
  return s.ok() ? "ok" : s.code == Status::Code::Cancelled ? "cancelled" : "failed";
}

} // namespace

Json param_value_json(const ParamValue& value) {
  struct Visitor {
    Json operator()(bool b) const { return b; }
    Json operator()(int64_t i) const { return i; }
    Json operator()(double d) const { return json_number(d); }
    Json operator()(const std::string& s) const { return s; }
    Json operator()(const Color& c) const {
      return Json::array({json_float(c.r), json_float(c.g), json_float(c.b)});
    }
  };
  return std::visit(Visitor{}, value);
}

Json output_value_json(const OutputValue& value) {
  struct Visitor {
    Json operator()(int64_t i) const { return i; }
    Json operator()(double d) const { return json_number(d); }
    Json operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{}, value);
}

Json filter_json(const RegisteredFilter& filter) {
  const FilterInfo& info = filter.info();
  Json j;
  j["id"] = info.id;
  j["name"] = info.name;
  j["category"] = category_name(info.category);
  j["description"] = info.description;
  j["plugin"] = filter.plugin;
  j["library"] = filter.path.empty() ? Json(nullptr) : Json(filter.path);
  Json params = Json::array();
  for (const ParamSpec& p : info.params) {
    Json q;
    q["name"] = p.name;
    q["type"] = param_type_name(p.type);
    q["label"] = p.label;
    q["help"] = p.help;
    q["default"] = param_value_json(p.default_value);
    q["min"] = bound_json(p, p.min);
    q["max"] = bound_json(p, p.max);
    q["choices"] = p.type == ParamType::Enum ? Json(p.choices) : Json(nullptr);
    params.push_back(std::move(q));
  }
  j["params"] = std::move(params);
  Json outputs = Json::array();
  for (const OutputSpec& o : info.outputs)
    outputs.push_back(Json{{"name", o.name}, {"help", o.help}});
  j["outputs"] = std::move(outputs);
  return j;
}

Json step_run_json(const StepRun& step) {
  Json j;
  j["filter"] = step.filter;
  j["plugin"] = step.plugin;
  Json params = Json::object();
  for (const auto& [name, value] : step.params.values())
    params[name] = param_value_json(value);
  j["params"] = std::move(params);
  j["status"] = status_name(step.result.status);
  j["message"] = step.result.status.ok() ? Json(nullptr) : Json(step.result.status.message);
  j["summary"] = step.result.summary;
  Json outputs = Json::object();
  for (const FilterOutput& o : step.result.outputs)
    outputs[o.name] = output_value_json(o.value);
  j["outputs"] = std::move(outputs);
  return j;
}

} // namespace aam::host
