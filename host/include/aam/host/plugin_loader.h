// Finding and loading filter plugins: shared libraries named
// `aamopt_filter_<name>.so` that export one C entry point
// (AAM_DECLARE_PLUGIN in aam/filter.h).
//
// Like MeshLab's PluginManager::checkPlugin, a library is refused with its
// own one-line message for each way it can be wrong (not loadable, no entry
// point, another filter ABI, another aamio major.minor, other build flags,
// another Document layout), and the other plugins keep working.
#pragma once

#include <aam/host/filter_registry.h>

#include <aam/filter.h>

#include <string>
#include <vector>

namespace aam::host {

/// One problem found while loading plugins. The CLI prints it as
/// `PATH: warning: MESSAGE` (format()).
struct LoadMessage {
  std::string path;    ///< the library or directory concerned
  std::string message; ///< one line, e.g. "built for filter ABI version 2, this aamopt uses 1; not loaded"

  std::string format() const { return path + ": warning: " + message; }
};

/// A directory to search, and whether its absence is worth a message (it is
/// for AAMOPT_PLUGIN_PATH entries, which someone typed; the installed
/// layout's directory is simply absent in a build tree).
struct PluginDirectory {
  std::string path;
  bool from_env = false;
};

/// The relative path from the directory of the aamopt binary to the
/// installed plugin directory: "../lib/aamopt" (from GNUInstallDirs).
const char* installed_plugin_subdir();

/// The directory of the running executable (readlink /proc/self/exe), or ""
/// when it cannot be read.
std::string executable_directory();

/// Where plugins are looked for, in this order: `exe_dir` (plugins built
/// next to aamopt), `exe_dir/../lib/aamopt` (installed layout), then each
/// entry of `plugin_path` (the value of AAMOPT_PLUGIN_PATH: colon-separated,
/// empty entries ignored; can be null). A directory named twice (by any
/// spelling that resolves to the same place) is kept at its first place.
std::vector<PluginDirectory> plugin_directories(const std::string& exe_dir, const char* plugin_path);

/// plugin_directories for the running program and its environment.
std::vector<PluginDirectory> default_plugin_directories();

/// Why this host cannot use a plugin's table, or "" when it can. Checks, in
/// this order, each with its own message naming both values: abi_version
/// (first: when it differs nothing else in the table can be trusted), the
/// aamio major.minor, build_flags, document_size, and the filter array.
std::string check_plugin(const aam_plugin_v1& plugin);

/// Loads one library: dlopen(RTLD_NOW | RTLD_LOCAL), dlsym of
/// AAM_PLUGIN_ENTRY_SYMBOL, check_plugin, then registers each filter.
/// Every problem (the library refused, or one of its filters) appends one
/// message. Returns true when the table was accepted.
///
/// Before dlopen, which runs the library's initializers, the file must be a
/// regular file (a FIFO is never opened blocking), owned by root or by the
/// user running aamopt, and not writable by every user; otherwise it is not
/// opened at all.
///
/// Libraries are never unloaded (no dlclose): the registry holds pointers to
/// filter objects inside them for the rest of the process, and unloading a
/// refused one gains nothing but the risk of running its static destructors
/// before ours.
bool load_plugin(const std::string& path, FilterRegistry& registry, std::vector<LoadMessage>& messages);

/// Loads every `aamopt_filter_*.so` of each directory: directories in the
/// order given, files sorted by name (byte order) within a directory, so
/// which of two filters with the same id wins never depends on the file
/// system's listing order. A directory is not searched (one message) when
/// it is owned by another user or writable by every user, or when it comes
/// from AAMOPT_PLUGIN_PATH as a relative path (it would depend on the
/// current directory).
void load_plugins(const std::vector<PluginDirectory>& directories, FilterRegistry& registry,
                  std::vector<LoadMessage>& messages);

} // namespace aam::host
