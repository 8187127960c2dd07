// Plugin search and loading (see plugin_loader.h).
#include <aam/host/plugin_loader.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace fs = std::filesystem;

#ifndef AAMOPT_PLUGIN_INSTALL_SUBDIR
#define AAMOPT_PLUGIN_INSTALL_SUBDIR "../lib/aamopt"
#endif

namespace aam::host {

namespace {

/// A key that is equal for every spelling of one existing path (symbolic
/// links, "..", a trailing slash).
std::string identity(const std::string& path) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(path, ec);
  std::string key = ec ? path : canonical.string();
  while (key.size() > 1 && key.back() == '/')
    key.pop_back();
  return key;
}

} // namespace

const char* installed_plugin_subdir() {
  return AAMOPT_PLUGIN_INSTALL_SUBDIR;
}

std::string executable_directory() {
  std::string buf(4096, '\0');
  ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size());
  if (n <= 0 || static_cast<size_t>(n) >= buf.size()) return {};
  buf.resize(static_cast<size_t>(n));
  return fs::path(buf).parent_path().string();
}

std::vector<PluginDirectory> plugin_directories(const std::string& exe_dir, const char* plugin_path) {
  std::vector<PluginDirectory> wanted;
  if (!exe_dir.empty()) {
    wanted.push_back({exe_dir, false});
    wanted.push_back({(fs::path(exe_dir) / installed_plugin_subdir()).lexically_normal().string(), false});
  }
  if (plugin_path) {
    std::string_view rest = plugin_path;
    while (true) {
      size_t colon = rest.find(':');
      std::string_view entry = rest.substr(0, colon);
      if (!entry.empty()) wanted.push_back({std::string(entry), true});
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  // note: the same directory twice would load each of its libraries twice
  // and report every filter as a duplicate of itself.
  std::vector<PluginDirectory> out;
  std::vector<std::string> seen;
  for (PluginDirectory& d : wanted) {
    std::string key = identity(d.path);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<PluginDirectory> default_plugin_directories() {
  return plugin_directories(executable_directory(), std::getenv("AAMOPT_PLUGIN_PATH"));
}

namespace {

std::string version_text(uint32_t v) {
  return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
}

std::string hex(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%x", v);
  return buf;
}

/// The bits of build_flags() in words, so a mismatch says what differs.
std::string flags_text(uint32_t flags) {
  std::string words = (flags & 1u) ? "64-bit" : "32-bit";
  words += (flags & 2u) ? ", C++11 std::string ABI" : ", old std::string ABI";
  if (flags & 4u) words += ", _GLIBCXX_DEBUG containers";
  return hex(flags) + " (" + words + ")";
}

/// Why a plugin directory or library may not be trusted, or "": it must be
/// owned by root or by the user running aamopt, and not writable by others
/// (as ld.so and Python's site rules refuse such places): dlopen runs a
/// library's initializers before its table can be checked, so a file anyone
/// could have put there never gets opened.
std::string untrusted(const struct stat& st) {
  if (st.st_uid != 0 && st.st_uid != ::geteuid())
    return "is owned by another user (uid " + std::to_string(st.st_uid) + ")";
  if (st.st_mode & S_IWOTH) return "is writable by every user";
  return {};
}

bool is_plugin_file_name(const std::string& name) {
  static const std::string prefix = "aamopt_filter_", suffix = ".so";
  return name.size() > prefix.size() + suffix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace

std::string check_plugin(const aam_plugin_v1& plugin) {
  if (plugin.abi_version != AAM_FILTER_ABI_VERSION)
    return "built for filter ABI version " + std::to_string(plugin.abi_version) +
           ", this aamopt uses version " + std::to_string(AAM_FILTER_ABI_VERSION) +
           "; not loaded (rebuild the plugin against this aamio)";
  const uint32_t host_version = AAMIO_VERSION_NUMBER;
  if (plugin.aamio_version / 100 != host_version / 100)
    return "built against aamio " + version_text(plugin.aamio_version) + ", this aamopt uses aamio " +
           version_text(host_version) + " (major.minor must match); not loaded";
  if (plugin.build_flags != build_flags())
    return "built with build flags " + flags_text(plugin.build_flags) + ", this aamopt with " +
           flags_text(build_flags()) + "; not loaded";
  if (plugin.document_size != sizeof(Document))
    return "sizeof(aam::Document) is " + std::to_string(plugin.document_size) + " in the plugin, " +
           std::to_string(sizeof(Document)) +
           " in this aamopt (built against other aamio headers); not loaded";
  if (plugin.filter_count > 0 && !plugin.filters)
    return "its table announces " + std::to_string(plugin.filter_count) +
           " filters but has no filter array; not loaded";
  return {};
}

bool load_plugin(const std::string& path, FilterRegistry& registry, std::vector<LoadMessage>& messages) {
  // A regular file we may trust, looked at without blocking (a FIFO named
  // like a plugin would otherwise hang dlopen's open).
  {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
      messages.push_back({path, std::string("cannot load: ") + std::strerror(errno)});
      return false;
    }
    struct stat st {};
    const bool ok = ::fstat(fd, &st) == 0;
    ::close(fd);
    if (!ok || !S_ISREG(st.st_mode)) {
      messages.push_back({path, "not a regular file; not loaded"});
      return false;
    }
    if (std::string why = untrusted(st); !why.empty()) {
      messages.push_back({path, why + "; not loaded (a plugin runs with aamopt's rights)"});
      return false;
    }
  }
  // note: RTLD_LOCAL keeps one plugin's symbols from satisfying another's
  // (two plugins may both define a helper `weld`); RTLD_NOW reports a
  // missing symbol here, as one message, instead of killing the process
  // in the middle of a filter.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = ::dlerror();
    std::string why = err ? err : "unknown error";
    // dlerror() usually starts with the path, which the message has already.
    if (why.compare(0, path.size() + 2, path + ": ") == 0) why.erase(0, path.size() + 2);
    messages.push_back({path, "cannot load: " + why});
    return false;
  }
  auto entry = reinterpret_cast<aam_plugin_entry_fn>(::dlsym(handle, AAM_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    messages.push_back({path, std::string("not an aamopt plugin: no ") + AAM_PLUGIN_ENTRY_SYMBOL +
                                  " symbol (declare one with AAM_DECLARE_PLUGIN); not loaded"});
    return false;
  }
  const aam_plugin_v1* plugin = entry();
  if (!plugin) {
    messages.push_back({path, std::string(AAM_PLUGIN_ENTRY_SYMBOL) + " returned no table; not loaded"});
    return false;
  }
  if (std::string problem = check_plugin(*plugin); !problem.empty()) {
    messages.push_back({path, problem});
    return false;
  }
  std::string name = plugin->name && *plugin->name ? plugin->name : fs::path(path).stem().string();
  size_t registered = 0;
  for (size_t i = 0; i < plugin->filter_count; ++i) {
    const Filter* filter = plugin->filters[i];
    if (!filter) {
      messages.push_back({path, "entry " + std::to_string(i) + " of its filter table is null; skipped"});
      continue;
    }
    if (std::string problem = registry.add(filter, name, path); !problem.empty())
      messages.push_back({path, problem});
    else
      ++registered;
  }
  registry.add_plugin({name, path, registered});
  return true;
}

void load_plugins(const std::vector<PluginDirectory>& directories, FilterRegistry& registry,
                  std::vector<LoadMessage>& messages) {
  std::vector<std::string> loaded; // canonical paths, so a symbolic link does not load a file twice
  for (const PluginDirectory& dir : directories) {
    std::error_code ec;
    if (dir.from_env && !fs::path(dir.path).is_absolute()) {
      // note: a relative entry would search wherever aamopt happens to be
      // started, e.g. a downloaded asset folder.
      messages.push_back({dir.path, "AAMOPT_PLUGIN_PATH entries must be absolute paths; not searched"});
      continue;
    }
    struct stat st {};
    if (::stat(dir.path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      if (dir.from_env)
        messages.push_back({dir.path, "AAMOPT_PLUGIN_PATH names this directory, which does not exist"});
      continue;
    }
    if (std::string why = untrusted(st); !why.empty()) {
      messages.push_back({dir.path, "plugin directory " + why + "; not searched"});
      continue;
    }
    std::vector<std::string> names;
    for (fs::directory_iterator it(dir.path, ec), end; !ec && it != end; it.increment(ec)) {
      std::string name = it->path().filename().string();
      if (is_plugin_file_name(name) && !it->is_directory(ec)) names.push_back(name);
    }
    if (ec) messages.push_back({dir.path, "cannot list the directory: " + ec.message()});
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      std::string path = (fs::path(dir.path) / name).string();
      std::string key = identity(path);
      if (std::find(loaded.begin(), loaded.end(), key) != loaded.end()) continue;
      loaded.push_back(key);
      load_plugin(path, registry, messages);
    }
  }
}

} // namespace aam::host
