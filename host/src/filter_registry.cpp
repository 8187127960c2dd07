// The filter registry (see filter_registry.h).
#include <aam/host/filter_registry.h>

#include <algorithm>
#include <exception>

namespace aam::host {

bool is_snake_case(std::string_view name) {
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

std::string check_params(const Filter& filter, const ParamSet& params) {
  try {
    return filter.check(params);
  } catch (const std::exception& e) {
    return std::string("internal error (the filter's parameter check threw): ") + e.what();
  } catch (...) {
    return "internal error (the filter's parameter check threw a non-standard exception)";
  }
}

namespace {

/// Why a filter's description cannot be used, or "". Checked once at load
/// time, so a plugin bug shows as one message instead of odd failures later.
std::string check_filter(const Filter& filter) {
  const FilterInfo& info = filter.info();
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
  for (size_t i = 0; i < info.outputs.size(); ++i) {
    const std::string& name = info.outputs[i].name;
    const std::string who = "filter '" + info.id + "': output '" + name + "'";
    if (!is_snake_case(name)) return who + " is not snake_case ([a-z][a-z0-9_]*)";
    for (size_t j = 0; j < i; ++j)
      if (info.outputs[j].name == name) return who + " is declared twice";
  }
  // note: the cross-parameter rule must accept the defaults: a step named
  // without parameters would otherwise be refused whatever the user does.
  if (std::string problem = check_params(filter, ParamSet::defaults(info)); !problem.empty())
    return "filter '" + info.id + "': its defaults fail its own parameter check (" + problem + ")";
  return {};
}

} // namespace

std::string FilterRegistry::add(const Filter* filter, std::string plugin, std::string path) {
  const FilterInfo& info = filter->info();
  if (std::string problem = check_filter(*filter); !problem.empty()) return problem + "; ignored";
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
