// Steps from command-line text and from pipeline files (see pipeline.h).
#include <aam/host/pipeline.h>
#include <aam/host/plan.h>

#include "message_text.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>

namespace aam::host {

using nlohmann::json;

Step default_step(const RegisteredFilter& filter) {
  return Step{filter.filter, filter.plugin, ParamSet::defaults(filter.info())};
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

std::string no_filter_message(std::string_view id, const FilterRegistry& registry) {
  return "no filter " + host_detail::quoted(id) + " (loaded: " + registry.id_list() + ")";
}

} // namespace

std::optional<Step> parse_step(std::string_view text, const FilterRegistry& registry, std::string* error,
                               std::vector<std::string>* given_names) {
  size_t colon = text.find(':');
  std::string_view id = trim(text.substr(0, colon));
  if (id.empty()) {
    *error = "expected a filter id before ':', got " + host_detail::quoted(text);
    return std::nullopt;
  }
  const RegisteredFilter* filter = registry.find(id);
  if (!filter) {
    *error = no_filter_message(id, registry);
    return std::nullopt;
  }
  Step step = default_step(*filter);
  if (colon == std::string_view::npos) {
    if (std::string problem = check_params(*filter->filter, step.params); !problem.empty()) {
      *error = std::string(id) + ": " + problem;
      return std::nullopt;
    }
    return step;
  }

  // Split at commas; a piece without '=' continues the previous value.
  std::vector<std::pair<std::string, std::string>> assignments;
  std::string_view rest = text.substr(colon + 1);
  while (!rest.empty()) {
    size_t comma = rest.find(',');
    std::string_view piece = rest.substr(0, comma);
    size_t eq = piece.find('=');
    if (eq != std::string_view::npos) {
      assignments.emplace_back(std::string(trim(piece.substr(0, eq))), std::string(piece.substr(eq + 1)));
    } else if (!assignments.empty()) {
      assignments.back().second += "," + std::string(piece);
    } else {
      *error = std::string(id) + ": expected key=value after '" + std::string(id) + ":', got " +
               host_detail::quoted(piece);
      return std::nullopt;
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  std::set<std::string> given;
  for (auto& [key, value] : assignments) {
    if (key.empty()) {
      *error = std::string(id) + ": expected a parameter name before '='";
      return std::nullopt;
    }
    if (!given.insert(key).second) {
      *error = std::string(id) + ": " + host_detail::escaped(key) + " is given twice";
      return std::nullopt;
    }
    if (std::string problem = step.params.set_text(filter->info(), key, trim(value)); !problem.empty()) {
      *error = problem;
      return std::nullopt;
    }
  }
  if (std::string problem = check_params(*filter->filter, step.params); !problem.empty()) {
    *error = std::string(id) + ": " + problem;
    return std::nullopt;
  }
  if (given_names) given_names->assign(given.begin(), given.end());
  return step;
}

namespace {

/// The position of byte `offset` (0-based) in `text`, lines and columns from 1.
void position_of(std::string_view text, size_t offset, uint32_t* line, uint32_t* column) {
  offset = std::min(offset, text.size());
  size_t line_start = 0;
  uint32_t l = 1;
  for (size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++l;
      line_start = i + 1;
    }
  *line = l;
  *column = static_cast<uint32_t>(offset - line_start + 1);
}

/// nlohmann's parse error text without its "[json.exception...] parse error
/// at line L, column C: " prefix (the position is reported separately).
std::string syntax_message(const json::parse_error& e) {
  std::string what = e.what();
  size_t at = what.find("column ");
  if (at != std::string::npos) at = what.find(": ", at);
  return at == std::string::npos ? what : what.substr(at + 2);
}

std::string join_keys(std::initializer_list<const char*> keys) {
  std::string s;
  for (const char* k : keys)
    s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

/// "unknown key 'x' (expected a, b)" for the first key of `object` not in `keys`.
std::string unknown_key(const json& object, std::initializer_list<const char*> keys) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = std::any_of(keys.begin(), keys.end(), [&](const char* k) { return it.key() == k; });
    if (!known) return "unknown key " + host_detail::quoted(it.key()) + " (expected " + join_keys(keys) + ")";
  }
  return {};
}

/// The JSON value `v` as the type of `spec`, or a message. Only the natural
/// JSON type is taken ("0.5" as a string is not a number): pipelines are
/// written by programs as often as by people, and a quoted number is more
/// likely a bug in the generator than a wish.
std::optional<ParamValue> json_to_value(const ParamSpec& spec, const json& v, std::string* problem) {
  auto wrong = [&](const char* want) {
    *problem =
        spec.name + " takes " + want + ", got " + (v.is_null() ? "null" : std::string("a ") + v.type_name());
    return std::nullopt;
  };
  switch (spec.type) {
  case ParamType::Bool:
    if (!v.is_boolean()) return wrong("true or false");
    return ParamValue{v.get<bool>()};
  case ParamType::Int:
    if (v.is_number_unsigned()) {
      if (v.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
        return wrong("an integer that fits in 64 bits");
      return ParamValue{static_cast<int64_t>(v.get<uint64_t>())};
    }
    if (!v.is_number_integer()) return wrong("an integer");
    return ParamValue{v.get<int64_t>()};
  case ParamType::Float:
  case ParamType::Percentage:
    if (!v.is_number()) return wrong("a number");
    return ParamValue{v.get<double>()};
  case ParamType::Enum:
  case ParamType::String:
  case ParamType::FilePath:
    if (!v.is_string())
      return wrong(spec.type == ParamType::Enum ? "one of its choices as a string" : "a string");
    return ParamValue{v.get<std::string>()};
  case ParamType::Color: {
    if (!v.is_array() || v.size() != 3 ||
        !std::all_of(v.begin(), v.end(), [](const json& c) { return c.is_number(); }))
      return wrong("[r, g, b] (three numbers in 0..1)");
    return ParamValue{Color{v[0].get<float>(), v[1].get<float>(), v[2].get<float>()}};
  }
  }
  return wrong("a value");
}

bool parse_output(const json& out, OutputSettings* settings, std::string* problem) {
  if (!out.is_object()) {
    *problem = std::string("output: expected an object, got ") + out.type_name();
    return false;
  }
  if (std::string u = unknown_key(out, {"encoding", "line_end", "precision"}); !u.empty()) {
    *problem = "output: " + u;
    return false;
  }
  if (out.contains("encoding")) {
    const json& e = out["encoding"];
    if (e == "text")
      settings->encoding = Encoding::Text;
    else if (e == "binary")
      settings->encoding = Encoding::Binary;
    else {
      *problem = "output: encoding must be \"text\" or \"binary\", got " + e.dump();
      return false;
    }
  }
  if (out.contains("line_end")) {
    const json& e = out["line_end"];
    if (e == "crlf")
      settings->line_end = LineEnd::CrLf;
    else if (e == "lf")
      settings->line_end = LineEnd::Lf;
    else {
      *problem = "output: line_end must be \"crlf\" or \"lf\", got " + e.dump();
      return false;
    }
    if (settings->encoding == Encoding::Binary) {
      *problem = "output: line_end applies to text output only (binary AAM uses LF)";
      return false;
    }
  }
  if (out.contains("precision")) {
    const json& p = out["precision"];
    if (!p.is_null()) {
      bool integral = p.is_number_integer() || p.is_number_unsigned();
      if (!integral || p.get<int64_t>() < 0 || p.get<int64_t>() > WriteOptions::kMaxPrecision) {
        *problem = "output: precision must be an integer in 0.." +
                   std::to_string(WriteOptions::kMaxPrecision) + " or null (shortest exact), got " + p.dump();
        return false;
      }
      settings->precision = static_cast<int>(p.get<int64_t>());
    }
  }
  return true;
}

/// One step object {"filter": ID, "params": {...}} at `where`; "" or the
/// problem. `given` gets the parameter names it sets.
std::string parse_json_step(const json& s, const std::string& where, const FilterRegistry& registry,
                            Step* out, std::vector<std::string>* given) {
  if (!s.is_object())
    return where + ": expected an object {\"filter\": ID, \"params\": {...}}, got " + s.type_name();
  if (std::string u = unknown_key(s, {"filter", "params"}); !u.empty()) return where + ": " + u;
  if (!s.contains("filter")) return where + ": missing \"filter\"";
  if (!s["filter"].is_string())
    return where + ": filter: expected a filter id string, got " + s["filter"].type_name();
  const std::string id = s["filter"].get<std::string>();
  const RegisteredFilter* filter = registry.find(id);
  if (!filter) return where + ": " + no_filter_message(id, registry);
  Step step = default_step(*filter);
  if (s.contains("params")) {
    const json& params = s["params"];
    if (!params.is_object())
      return where + ": " + id + ": params: expected an object, got " + params.type_name();
    for (auto it = params.begin(); it != params.end(); ++it) {
      const ParamSpec* spec = filter->info().find_param(it.key());
      if (!spec) return where + ": " + step.params.set(filter->info(), it.key(), ParamValue{});
      std::string problem;
      std::optional<ParamValue> value = json_to_value(*spec, it.value(), &problem);
      if (!value) return where + ": " + id + ": " + problem;
      if (problem = step.params.set(filter->info(), it.key(), std::move(*value)); !problem.empty())
        return where + ": " + problem;
      if (given) given->push_back(it.key());
    }
  }
  if (std::string problem = check_params(*filter->filter, step.params); !problem.empty())
    return where + ": " + id + ": " + problem;
  *out = std::move(step);
  return {};
}

/// An array of step objects at `where`; "" or the problem.
std::string parse_steps(const json& steps, const std::string& where, const FilterRegistry& registry,
                        std::vector<Step>* out) {
  if (!steps.is_array()) return where + ": expected an array, got " + steps.type_name();
  for (size_t i = 0; i < steps.size(); ++i) {
    Step step;
    if (std::string problem =
            parse_json_step(steps[i], where + "[" + std::to_string(i) + "]", registry, &step, nullptr);
        !problem.empty())
      return problem;
    out->push_back(std::move(step));
  }
  return {};
}

/// The "lod" object: {"ratios": [...], "reduce": step, "finish": [steps]}.
std::string parse_lod(const json& lod, const FilterRegistry& registry, std::optional<LodChain>* out) {
  if (!lod.is_object())
    return std::string("lod: expected an object {\"ratios\": [...], \"reduce\": {...}}, got ") +
           lod.type_name();
  if (std::string u = unknown_key(lod, {"ratios", "reduce", "finish"}); !u.empty()) return "lod: " + u;
  LodChain chain;
  if (!lod.contains("ratios")) return "lod: missing \"ratios\": [0.5, 0.25, ...]";
  const json& ratios = lod["ratios"];
  if (!ratios.is_array())
    return std::string("lod: ratios: expected an array of numbers, got ") + ratios.type_name();
  for (const json& r : ratios) {
    if (!r.is_number()) return std::string("lod: ratios: expected numbers, got a ") + r.type_name();
    chain.ratios.push_back(r.get<double>());
  }
  if (std::string problem = check_lod_ratios(chain.ratios); !problem.empty())
    return "lod: ratios: " + problem;
  if (!lod.contains("reduce")) return "lod: missing \"reduce\": {\"filter\": ID, \"params\": {...}}";
  std::vector<std::string> given;
  if (std::string problem = parse_json_step(lod["reduce"], "lod: reduce", registry, &chain.reduce, &given);
      !problem.empty())
    return problem;
  if (std::string problem = check_reducer(chain.reduce, given); !problem.empty())
    return "lod: reduce: " + problem;
  if (lod.contains("finish"))
    if (std::string problem = parse_steps(lod["finish"], "lod: finish", registry, &chain.finish);
        !problem.empty())
      return problem;
  *out = std::move(chain);
  return {};
}

} // namespace

std::optional<Pipeline> parse_pipeline(std::string_view json_text, const FilterRegistry& registry,
                                       PipelineError* error) {
  // note: nlohmann keeps the last of two equal keys without a word; the
  // callback sees every key, so a repeated one (one value silently lost)
  // becomes an error like any other mistake in the file.
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  auto callback = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) open_objects.emplace_back();
    if (event == json::parse_event_t::object_end && !open_objects.empty()) open_objects.pop_back();
    if (event == json::parse_event_t::key && !open_objects.empty() && duplicate.empty() &&
        !open_objects.back().insert(parsed.get<std::string>()).second)
      duplicate = parsed.get<std::string>();
    return true;
  };
  json root;
  try {
    root = json::parse(json_text.begin(), json_text.end(), callback, /*allow_exceptions=*/true,
                       /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    position_of(json_text, e.byte > 0 ? e.byte - 1 : 0, &error->line, &error->column);
    error->message = syntax_message(e);
    return std::nullopt;
  } catch (const json::exception& e) {
    // note: a number too large for a double (1e999) is an out_of_range
    // error without a position; the library quotes the literal, so find it.
    std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    const std::string literal =
        open != std::string::npos && close > open ? what.substr(open + 1, close - open - 1) : "";
    const size_t at = literal.empty() ? std::string_view::npos : json_text.find(literal);
    if (at != std::string_view::npos)
      position_of(json_text, at, &error->line, &error->column);
    else
      error->line = error->column = 0;
    error->message =
        literal.empty() ? "not valid JSON" : "the number " + literal + " is out of range (beyond a double)";
    return std::nullopt;
  }
  auto fail = [&](std::string message) {
    error->line = error->column = 0;
    error->message = std::move(message);
    return std::nullopt;
  };
  if (!duplicate.empty())
    return fail("key " + host_detail::quoted(duplicate) + " appears twice in one object");
  if (!root.is_object()) return fail(std::string("expected a JSON object, got ") + root.type_name());
  if (std::string u = unknown_key(root, {"schema", "description", "steps", "lod", "output"}); !u.empty())
    return fail(u);
  if (!root.contains("schema")) return fail(std::string("missing \"schema\": \"") + kPipelineSchema + "\"");
  if (root["schema"] != kPipelineSchema)
    return fail("schema " + root["schema"].dump() + " is not supported; this aamopt reads \"" +
                kPipelineSchema + "\"");
  if (root.contains("description") && !root["description"].is_string())
    return fail(std::string("description: expected a string, got ") + root["description"].type_name());
  if (!root.contains("steps")) return fail("missing \"steps\": [{\"filter\": ID, \"params\": {...}}, ...]");
  const json& steps = root["steps"];
  if (!steps.is_array()) return fail(std::string("steps: expected an array, got ") + steps.type_name());
  if (steps.empty() && !root.contains("lod"))
    return fail("steps: empty (a pipeline runs at least one filter, or has an LOD chain)");

  Pipeline pipeline;
  if (std::string problem = parse_steps(steps, "steps", registry, &pipeline.steps); !problem.empty())
    return fail(problem);
  if (root.contains("lod")) {
    if (std::string problem = parse_lod(root["lod"], registry, &pipeline.lod); !problem.empty())
      return fail(problem);
  }
  if (root.contains("output")) {
    std::string problem;
    if (!parse_output(root["output"], &pipeline.output, &problem)) return fail(problem);
  }
  return pipeline;
}

} // namespace aam::host
