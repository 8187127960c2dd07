// The filters the host knows: every filter of every loaded plugin, sorted by
// id, each with the plugin and library it came from.
//
// Ids are what command lines and pipelines bind to (`--filter weld:...`,
// `{"filter": "weld"}`), so the registry refuses what would make them
// ambiguous or unparsable: a second filter with a taken id (the first one
// loaded wins), an id or parameter name that is not snake_case, a default
// value its own parameter rejects.
#pragma once

#include <aam/filter.h>

#include <string>
#include <string_view>
#include <vector>

namespace aam::host {

/// A filter and where it came from.
struct RegisteredFilter {
  const Filter* filter = nullptr;
  std::string plugin; ///< the plugin's name ("core")
  std::string path;   ///< the library file; "" for a filter added by the program itself

  const FilterInfo& info() const { return filter->info(); }
};

/// A plugin whose table was accepted.
struct PluginRecord {
  std::string name;
  std::string path;
  size_t filter_count = 0; ///< filters of its table that were registered
};

/// True for `[a-z][a-z0-9_]*`: the shape of filter ids and parameter names.
bool is_snake_case(std::string_view name);

/// Filter::check of `params`, with a throwing check (a bug in a plugin)
/// turned into a message: "" when the parameters make sense together.
std::string check_params(const Filter& filter, const ParamSet& params);

class FilterRegistry {
public:
  /// Registers `filter` (which must outlive the registry). Returns "" on
  /// success, else why it was refused, as one line without the path:
  /// "filter 'weld' ignored: already provided by plugin 'core' (/x/aamopt_filter_core.so)".
  /// Must: filter is not null.
  std::string add(const Filter* filter, std::string plugin, std::string path);

  /// Records an accepted plugin (for `aamopt filters`).
  void add_plugin(PluginRecord plugin) { plugins_.push_back(std::move(plugin)); }

  /// The filter with this id, or nullptr.
  const RegisteredFilter* find(std::string_view id) const;

  /// Every filter, sorted by id (byte order): the same list whatever order
  /// the plugins were loaded in.
  const std::vector<RegisteredFilter>& filters() const { return filters_; }
  /// Accepted plugins in load order.
  const std::vector<PluginRecord>& plugins() const { return plugins_; }

  /// "cleanup, normals, weld" (for "no filter 'x'" messages); "none" when empty.
  std::string id_list() const;

private:
  std::vector<RegisteredFilter> filters_;
  std::vector<PluginRecord> plugins_;
};

} // namespace aam::host
