// Loading the filter plugins for the CLI (see plugins.h).
#include "plugins.h"

#include <fmt/format.h>

namespace aam::cli {

const LoadedFilters& loaded_filters() {
  static const LoadedFilters loaded = [] {
    LoadedFilters l;
    l.directories = host::default_plugin_directories();
    host::load_plugins(l.directories, l.registry, l.messages);
    for (const host::LoadMessage& m : l.messages)
      fmt::print(stderr, "{}\n", m.format());
    return l;
  }();
  return loaded;
}

std::string searched_directories(const LoadedFilters& loaded) {
  std::string s;
  for (const host::PluginDirectory& d : loaded.directories)
    s += (s.empty() ? "" : ", ") + d.path;
  return s.empty() ? "none" : s;
}

} // namespace aam::cli
