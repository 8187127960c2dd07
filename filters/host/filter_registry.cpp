// The filter registry (see filter_registry.h).
#include "filter_registry.h"

#include <algorithm>

namespace aam::host {

bool is_snake_case(std::string_view name) {
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

namespace {

/// Why a filter's description cannot be used, or "". Checked once at load
/// time, so a plugin bug shows as one message instead of odd failures later.
std::string check_info(const FilterInfo& info) {
  if (!is_snake_case(info.id)) return "filter id '" + info.id + "' is not snake_case ([a-z][a-z0-9_]*)";
  for (size_t i = 0; i < info.params.size(); ++i) {
    const ParamSpec& p = info.params[i];
    const std::string who = "filter '" + info.id + "': parameter '" + p.name + "'";
    if (!is_snake_case(p.name)) return who + " is not snake_case ([a-z][a-z0-9_]*)";
    for (size_t j = 0; j < i; ++j)
      if (info.params[j].name == p.name) return who + " is declared twice";
    if (p.type == ParamType::Enum && p.choices.empty()) return who + " is an enum without choices";
    // note: set() checks type, range and choices exactly as for a user's
    // value, so a default that set() refuses could never be given back.
    ParamSet scratch;
    if (std::string problem = scratch.set(info, p.name, p.default_value); !problem.empty())
      return who + ": its default is refused (" + problem + ")";
  }
  return {};
}

} // namespace

std::string FilterRegistry::add(const Filter* filter, std::string plugin, std::string path) {
  const FilterInfo& info = filter->info();
  if (std::string problem = check_info(info); !problem.empty()) return problem + "; ignored";
  auto at =
      std::lower_bound(filters_.begin(), filters_.end(), info.id,
                       [](const RegisteredFilter& f, const std::string& id) { return f.info().id < id; });
  if (at != filters_.end() && at->info().id == info.id)
    return "filter '" + info.id + "' ignored: already provided by plugin '" + at->plugin + "'" +
           (at->path.empty() ? "" : " (" + at->path + ")");
  filters_.insert(at, RegisteredFilter{filter, std::move(plugin), std::move(path)});
  return {};
}

const RegisteredFilter* FilterRegistry::find(std::string_view id) const {
  auto at =
      std::lower_bound(filters_.begin(), filters_.end(), id,
                       [](const RegisteredFilter& f, std::string_view key) { return f.info().id < key; });
  return at != filters_.end() && at->info().id == id ? &*at : nullptr;
}

std::string FilterRegistry::id_list() const {
  std::string list;
  for (const RegisteredFilter& f : filters_)
    list += (list.empty() ? "" : ", ") + f.info().id;
  return list.empty() ? "none" : list;
}

} // namespace aam::host
