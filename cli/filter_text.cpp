// Filter descriptions for people (see filter_text.h).
#include "filter_text.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

namespace aam::cli {

std::string wrap(const std::string& text, const std::string& indent, size_t width) {
  std::string out, line;
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!line.empty() && indent.size() + line.size() + 1 + w.size() > width) {
      out += indent + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) out += indent + line + "\n";
  return out;
}

namespace {

std::string bound(double v) {
  return param_value_text(ParamValue{v});
}

} // namespace

std::string describe_param(const ParamSpec& p) {
  std::string s = param_type_name(p.type);
  if (p.type == ParamType::Enum) {
    std::string choices;
    for (const std::string& c : p.choices)
      choices += (choices.empty() ? "" : " | ") + c;
    s += " (" + choices + ")";
  }
  std::string def = param_value_text(p.default_value);
  s += ", default " + (def.empty() ? std::string("\"\"") : def);
  bool ranged = p.type == ParamType::Int || p.type == ParamType::Float || p.type == ParamType::Percentage;
  if (ranged && !(std::isinf(p.min) && std::isinf(p.max)))
    s += ", range " + (std::isinf(p.min) ? std::string() : bound(p.min)) + ".." +
         (std::isinf(p.max) ? std::string() : bound(p.max));
  if (p.type == ParamType::Percentage) s += " (% of the bounding-box diagonal)";
  return s;
}

std::string describe_filter(const host::RegisteredFilter& filter, bool library) {
  const FilterInfo& info = filter.info();
  std::string s = fmt::format("{}: {} [{}] (plugin {}{})\n", info.id, info.name, category_name(info.category),
                              filter.plugin, library && !filter.path.empty() ? ", " + filter.path : "");
  s += wrap(info.description, "  ");
  if (info.params.empty()) {
    s += "  no parameters\n";
    return s;
  }
  s += "  parameters:\n";
  for (const ParamSpec& p : info.params) {
    s += fmt::format("    {}: {}\n", p.name, describe_param(p));
    s += wrap(p.help.empty() ? p.label : p.help, "        ");
  }
  return s;
}

} // namespace aam::cli
