// The filter contract's data: names of categories and types, parameter sets
// (see aam/filter.h).
#include <aam/filter.h>

#include "message_text.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace aam {

const char* category_name(FilterCategory category) {
  switch (category) {
  case FilterCategory::Cleaning: return "cleaning";
  case FilterCategory::Normals: return "normals";
  case FilterCategory::Remeshing: return "remeshing";
  case FilterCategory::Texture: return "texture";
  case FilterCategory::Compression: return "compression";
  case FilterCategory::Lighting: return "lighting";
  case FilterCategory::Measure: return "measure";
  }
  return "cleaning";
}

const char* param_type_name(ParamType type) {
  switch (type) {
  case ParamType::Bool: return "bool";
  case ParamType::Int: return "int";
  case ParamType::Float: return "float";
  case ParamType::Percentage: return "percentage";
  case ParamType::Enum: return "enum";
  case ParamType::String: return "string";
  case ParamType::Color: return "color";
  case ParamType::FilePath: return "path";
  }
  return "bool";
}

const ParamSpec* FilterInfo::find_param(std::string_view name) const {
  for (const ParamSpec& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

ParamSet ParamSet::defaults(const FilterInfo& info) {
  ParamSet set;
  for (const ParamSpec& p : info.params)
    set.values_.emplace_back(p.name, p.default_value);
  return set;
}

namespace {

std::string format_number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string range_text(const ParamSpec& p) {
  std::string lo = std::isinf(p.min) ? "" : format_number(p.min);
  std::string hi = std::isinf(p.max) ? "" : format_number(p.max);
  return lo + ".." + hi;
}

/// Checks a value against its spec; "" when it fits.
std::string check_value(const FilterInfo& info, const ParamSpec& p, const ParamValue& v) {
  const std::string who = info.id + ": " + p.name;
  switch (p.type) {
  case ParamType::Bool:
    if (!std::holds_alternative<bool>(v)) return who + " takes true or false";
    return {};
  case ParamType::Int: {
    if (!std::holds_alternative<int64_t>(v)) return who + " takes an integer";
    double d = static_cast<double>(std::get<int64_t>(v));
    if (d < p.min || d > p.max)
      return who + " must be in " + range_text(p) + ", got " + std::to_string(std::get<int64_t>(v));
    return {};
  }
  case ParamType::Float:
  case ParamType::Percentage: {
    if (!std::holds_alternative<double>(v)) return who + " takes a number";
    double d = std::get<double>(v);
    if (!std::isfinite(d)) return who + " must be a finite number";
    if (d < p.min || d > p.max) return who + " must be in " + range_text(p) + ", got " + format_number(d);
    return {};
  }
  case ParamType::Enum: {
    if (!std::holds_alternative<std::string>(v)) return who + " takes one of its choices";
    for (const std::string& c : p.choices)
      if (c == std::get<std::string>(v)) return {};
    std::string list;
    for (const std::string& c : p.choices)
      list += (list.empty() ? "" : ", ") + c;
    return who + " must be one of " + list + ", got " + host_detail::quoted(std::get<std::string>(v));
  }
  case ParamType::String:
  case ParamType::FilePath:
    if (!std::holds_alternative<std::string>(v)) return who + " takes text";
    return {};
  case ParamType::Color: {
    if (!std::holds_alternative<Color>(v)) return who + " takes a color r,g,b";
    const Color& c = std::get<Color>(v);
    for (float f : {c.r, c.g, c.b})
      if (!(f >= 0.0f && f <= 1.0f)) return who + " components must be in 0..1";
    return {};
  }
  }
  return {};
}

bool parse_double(std::string_view text, double* out) {
  const char* p = text.data();
  const char* end = text.data() + text.size();
  if (p < end && *p == '+') ++p; // from_chars takes no '+'
  auto r = std::from_chars(p, end, *out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(*out);
}

std::string format_component(float v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

} // namespace

std::string ParamSet::set(const FilterInfo& info, std::string_view name, ParamValue value) {
  const ParamSpec* spec = info.find_param(name);
  if (!spec) {
    std::string list;
    for (const ParamSpec& p : info.params)
      list += (list.empty() ? "" : ", ") + p.name;
    return info.id + ": no parameter " + host_detail::quoted(name) +
           (list.empty() ? " (it has none)" : " (it has " + list + ")");
  }
  std::string problem = check_value(info, *spec, value);
  if (!problem.empty()) return problem;
  if (values_.size() != info.params.size()) *this = defaults(info);
  for (auto& [n, v] : values_)
    if (n == name) v = std::move(value);
  return {};
}

std::string ParamSet::set_text(const FilterInfo& info, std::string_view name, std::string_view text) {
  const ParamSpec* spec = info.find_param(name);
  if (!spec) return set(info, name, ParamValue{}); // the "no parameter" message
  const std::string who = info.id + ": " + spec->name;
  switch (spec->type) {
  case ParamType::Bool:
    if (text == "true" || text == "1" || text == "yes" || text == "on") return set(info, name, true);
    if (text == "false" || text == "0" || text == "no" || text == "off") return set(info, name, false);
    return who + " takes true or false, got " + host_detail::quoted(text);
  case ParamType::Int: {
    int64_t v = 0;
    const char* p = text.data();
    if (!text.empty() && *p == '+') ++p;
    auto r = std::from_chars(p, text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size())
      return who + " takes an integer, got " + host_detail::quoted(text);
    return set(info, name, v);
  }
  case ParamType::Float:
  case ParamType::Percentage: {
    std::string_view t = text;
    if (spec->type == ParamType::Percentage && !t.empty() && t.back() == '%') t.remove_suffix(1);
    double v = 0;
    if (!parse_double(t, &v)) return who + " takes a number, got " + host_detail::quoted(text);
    return set(info, name, v);
  }
  case ParamType::Enum:
  case ParamType::String:
  case ParamType::FilePath: return set(info, name, std::string(text));
  case ParamType::Color: {
    Color c;
    if (text.size() == 7 && text[0] == '#') {
      unsigned rgb = 0;
      auto r = std::from_chars(text.data() + 1, text.data() + 7, rgb, 16);
      if (r.ec != std::errc() || r.ptr != text.data() + 7)
        return who + " takes r,g,b or #rrggbb, got " + host_detail::quoted(text);
      c = {((rgb >> 16) & 255) / 255.0f, ((rgb >> 8) & 255) / 255.0f, (rgb & 255) / 255.0f};
      return set(info, name, c);
    }
    float* parts[3] = {&c.r, &c.g, &c.b};
    std::string_view rest = text;
    for (int i = 0; i < 3; ++i) {
      size_t comma = rest.find(',');
      std::string_view part = i < 2 ? rest.substr(0, comma) : rest;
      double v = 0;
      if ((i < 2 && comma == std::string_view::npos) || !parse_double(part, &v))
        return who + " takes r,g,b or #rrggbb, got " + host_detail::quoted(text);
      *parts[i] = static_cast<float>(v);
      if (i < 2) rest.remove_prefix(comma + 1);
    }
    return set(info, name, c);
  }
  }
  return who + ": unknown type";
}

const ParamValue& ParamSet::get(std::string_view name) const {
  for (const auto& [n, v] : values_)
    if (n == name) return v;
  throw std::logic_error("ParamSet: no parameter '" + std::string(name) +
                         "' (a filter asked for a name it did not declare)");
}

namespace {
template <class T> const T& typed(const ParamValue& v, std::string_view name) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw std::logic_error("ParamSet: parameter '" + std::string(name) + "' read as the wrong type");
}
} // namespace

bool ParamSet::get_bool(std::string_view name) const {
  return typed<bool>(get(name), name);
}
int64_t ParamSet::get_int(std::string_view name) const {
  return typed<int64_t>(get(name), name);
}
double ParamSet::get_float(std::string_view name) const {
  return typed<double>(get(name), name);
}
const std::string& ParamSet::get_string(std::string_view name) const {
  return typed<std::string>(get(name), name);
}
Color ParamSet::get_color(std::string_view name) const {
  return typed<Color>(get(name), name);
}

std::string param_value_text(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Color& c) const {
      return format_component(c.r) + "," + format_component(c.g) + "," + format_component(c.b);
    }
  };
  return std::visit(Visitor{}, value);
}

} // namespace aam
