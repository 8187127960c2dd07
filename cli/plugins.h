// The filters aamopt can run: the plugins found next to the binary, in the
// installed plugin directory and in $AAMOPT_PLUGIN_PATH (aam/host/plugin_loader.h).
// Only the commands that run or list filters load them (and `convert` when
// it writes OBJ or PLY normals), so `info`, `validate` and the other
// conversions never depend on a plugin's health.
#pragma once

#include <aam/host/filter_registry.h>
#include <aam/host/plugin_loader.h>

#include <vector>

namespace aam::cli {

struct LoadedFilters {
  host::FilterRegistry registry;
  std::vector<host::PluginDirectory> directories; ///< searched, in order
  std::vector<host::LoadMessage> messages;        ///< also printed on stderr
};

/// Loads the plugins once per process and prints each load problem as one
/// line on stderr (`PATH: warning: ...`), whatever --quiet says: a broken
/// plugin is worth knowing about in an unattended run's log. Later calls
/// return the same object (filters stay valid until exit).
const LoadedFilters& loaded_filters();

/// "dir1, dir2, ..." of the directories searched (for "no filter" hints).
std::string searched_directories(const LoadedFilters& loaded);

} // namespace aam::cli
