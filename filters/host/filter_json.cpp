// Filters and runs as JSON (see filter_json.h).
#include "filter_json.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace aam::host {

using Json = nlohmann::ordered_json;

namespace {

/// A float as the double whose shortest text is the float's shortest text
/// (0.1f gives 0.1, not 0.10000000149011612).
Json float_json(float v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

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
    Json operator()(double d) const { return std::isfinite(d) ? Json(d) : Json(nullptr); }
    Json operator()(const std::string& s) const { return s; }
    Json operator()(const Color& c) const {
      return Json::array({float_json(c.r), float_json(c.g), float_json(c.b)});
    }
  };
  return std::visit(Visitor{}, value);
}

Json output_value_json(const OutputValue& value) {
  struct Visitor {
    Json operator()(int64_t i) const { return i; }
    Json operator()(double d) const { return std::isfinite(d) ? Json(d) : Json(nullptr); }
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
