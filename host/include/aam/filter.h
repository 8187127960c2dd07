// The filter contract (library aamio::filter, the host layer): what a filter
// is, how it describes its parameters and outputs, and how a plugin hands its
// filters to the host.
//
// Modelled on MeshLab's filter plugins (parameters described as data, a
// headless apply, results as named values) and glTF-Transform's transforms
// (a document changed in place, composable in a pipeline), without a GUI
// toolkit: a plugin is a shared library with one C entry point that returns
// an aam_plugin_v1 table of Filter objects. A filter declares its parameters
// and outputs once, in a binding table (aam/filter_binding.h), from which its
// FilterInfo, the unpacking into its options struct and its report come.
//
// A filter is a pure function of the document and its parameters: no clock,
// no network, no hidden state, so a build farm can cache and distribute runs.
#pragma once

#include <aam/aamio.h>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

/// Bumped whenever Filter, FilterInfo, ParamSet, Progress, FilterResult or
/// aam_plugin_v1 change in a way an already built plugin would not survive.
/// 2: FilterInfo::outputs, Filter::check. 3: FilterResult::files,
/// Progress::phase.
#define AAM_FILTER_ABI_VERSION 3

#define AAMIO_VERSION_NUMBER (AAMIO_VERSION_MAJOR * 10000 + AAMIO_VERSION_MINOR * 100 + AAMIO_VERSION_PATCH)

namespace aam {

enum class FilterCategory : uint8_t { Cleaning, Normals, Remeshing, Texture, Compression, Lighting, Measure };
/// "cleaning", "normals", "remeshing", "texture", "compression", "lighting", "measure".
const char* category_name(FilterCategory category);

/// Parameter types. Values (ParamValue): Bool -> bool; Int -> int64_t;
/// Float and Percentage -> double (a percentage is of the bounding-box
/// diagonal: 1.0 means 1 %); Enum, String, FilePath -> std::string;
/// Color -> Color (components in 0..1).
enum class ParamType : uint8_t { Bool, Int, Float, Percentage, Enum, String, Color, FilePath };
/// "bool", "int", "float", "percentage", "enum", "string", "color", "path".
const char* param_type_name(ParamType type);

using ParamValue = std::variant<bool, int64_t, double, std::string, Color>;

/// One parameter, described as data so that the CLI, pipelines and `filters
/// --json` list, parse and check it without knowing the filter.
struct ParamSpec {
  std::string name; ///< machine name for command lines and pipelines: "tolerance"
  ParamType type = ParamType::Bool;
  std::string label; ///< for people: "Tolerance"
  std::string help;  ///< one sentence; says the unit
  ParamValue default_value;
  double min = -std::numeric_limits<double>::infinity(); ///< Int, Float, Percentage: inclusive
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices; ///< Enum: the accepted values
};

/// One named result a filter reports after a run (FilterResult::outputs).
struct OutputSpec {
  std::string name; ///< snake_case, stable: "vertices_merged"
  std::string help; ///< one sentence for people and the documentation
};

/// What a filter is: a stable snake_case id (scripts bind to it, never to the
/// name), a display name, a one-paragraph description, a category, its
/// parameters in display order and the outputs it reports, in report order
/// (empty when a filter does not declare them).
struct FilterInfo {
  std::string id;
  std::string name;
  std::string description;
  FilterCategory category = FilterCategory::Cleaning;
  std::vector<ParamSpec> params;
  std::vector<OutputSpec> outputs;

  const ParamSpec* find_param(std::string_view name) const;
};

/// Parameter names with a meaning across filters: a plan that reduces a
/// document level by level (an LOD chain, aam/host/plan.h) sets these on its
/// reducing step, whichever filter that is. A filter that reduces triangles
/// should name its targets so.
/// Int: keep at most N triangles.
inline constexpr std::string_view kTargetTrianglesParam = "target_triangles";
/// Float: keep this fraction (0..1] of the triangles.
inline constexpr std::string_view kRatioParam = "ratio";
/// Output, text: why a reducing step stopped well above its target (empty
/// when it did not); a plan passes it on to the user.
inline constexpr std::string_view kLimitOutput = "limit";
/// String: the stem of the file the document will be written to (no
/// directory, no extension: "scene" for out/scene.aam), after which a filter
/// that makes files of its own (FilterResult::files) names them. A plan sets
/// it on every step that declares it and leaves it empty ("", the default)
/// (plan.h); a filter must still work with it empty (a name of its own).
inline constexpr std::string_view kOutputNameParam = "output_name";
/// Path: the directory of the file the document was read from, where the
/// files it names (a material's texture images) are looked up. A plan sets
/// it like kOutputNameParam; "" (the default) means: do not read them.
inline constexpr std::string_view kInputDirectoryParam = "input_dir";

/// The values of a filter's parameters: every parameter of the FilterInfo it
/// was made for has one (its default unless set). Setting checks the type,
/// range and choices and returns a message ("weld: tolerance must be in
/// 0..100, got 150") or "" on success; nothing is clamped silently.
class ParamSet {
public:
  ParamSet() = default;
  /// Every parameter at its default.
  static ParamSet defaults(const FilterInfo& info);

  std::string set(const FilterInfo& info, std::string_view name, ParamValue value);
  /// Parses `text` as the parameter's type: "true"/"false", "1"/"0", "yes"/"no" or "on"/"off"
  /// for bool, decimal for int, float (also "0.5%" for a percentage), one of
  /// the choices for enum, "r,g,b" or "#rrggbb" for color, anything for
  /// string and path.
  std::string set_text(const FilterInfo& info, std::string_view name, std::string_view text);

  // Typed access for the filter that declared the parameter. Must: the name
  // exists with that type (a mismatch is a bug in the filter: std::logic_error).
  bool get_bool(std::string_view name) const;
  int64_t get_int(std::string_view name) const;
  double get_float(std::string_view name) const;              ///< Float and Percentage
  const std::string& get_string(std::string_view name) const; ///< Enum, String, FilePath
  Color get_color(std::string_view name) const;

  /// The values in the FilterInfo's parameter order.
  const std::vector<std::pair<std::string, ParamValue>>& values() const { return values_; }

private:
  const ParamValue& get(std::string_view name) const;
  std::vector<std::pair<std::string, ParamValue>> values_;
};

/// Text of a value as set_text accepts it ("0.5", "true", "angle", "1,0.5,0").
std::string param_value_text(const ParamValue& value);

/// Progress and cancellation of a running filter.
class Progress {
public:
  virtual ~Progress() = default;
  /// `fraction` of this filter's work is done (0..1, non-decreasing). Returns
  /// false when the run is cancelled: the filter should stop soon, leave the
  /// document valid, and return Status::Code::Cancelled.
  virtual bool update(double fraction) {
    (void)fraction;
    return true;
  }
  /// A phase of the filter's work begins, for people (a bar shows its name
  /// and rate) and for the caller's timing (a filter itself reads no clock:
  /// its outputs stay deterministic). `name` is short ("trace"); the phase
  /// lasts while the fraction goes from `from` to `to` and does `units` of
  /// `unit` ("texels") evenly over that span; units 0: no count.
  virtual void phase(std::string_view name, double from, double to, uint64_t units, std::string_view unit) {
    (void)name, (void)from, (void)to, (void)units, (void)unit;
  }
};

/// A named result of a run: counts removed, error reached, ...
using OutputValue = std::variant<int64_t, double, std::string>;
struct FilterOutput {
  std::string name; ///< snake_case, stable: "vertices_merged"
  OutputValue value;
};

/// A file a filter makes beside the document it changes (a lightmap page
/// the document names in a `TS:` block): a plain file name, relative to the
/// directory the document is written to, and its bytes. The host writes
/// every file of a run together with the document, all or none, and
/// refuses a name with a directory in it ('/'), "." or "..", or control
/// characters.
struct FilterFile {
  std::string name;
  std::string bytes;
};

struct FilterResult {
  Status status;
  std::vector<FilterOutput> outputs; ///< in a fixed order
  std::string summary;               ///< one line for people: "merged 120 vertices, ..."
  std::vector<FilterFile> files;     ///< files to write beside the document (usually none)

  void add(std::string name, OutputValue value) { outputs.push_back({std::move(name), std::move(value)}); }
};

/// A filter. Implementations are stateless (apply is const): one object
/// serves every run, from any thread.
class Filter {
public:
  virtual ~Filter() = default;
  virtual const FilterInfo& info() const = 0;
  /// Checks the parameters against each other (each one alone is already in
  /// its range): "" when they make sense together, else one line without the
  /// filter id ("ratio, target_triangles and max_error are all 0: nothing
  /// would stop it"). The host calls it when a step is set up, before any
  /// file is read, so that a combination no asset could run with is a usage
  /// error, not a failure per asset. Default: no cross-parameter rule.
  virtual std::string check(const ParamSet& params) const {
    (void)params;
    return {};
  }
  /// Changes `doc` in place. Must leave it valid (check_document empty) on
  /// every outcome, so a failed or cancelled step never damages a file.
  /// Works on every kind of document: `Full` frames get the same vertex
  /// remap, character objects stay in their local frames, groups stay on
  /// their sub-materials.
  virtual FilterResult apply(Document& doc, const ParamSet& params, Progress& progress) const = 0;
};

/// Bits describing the C++ ABI a plugin's Filter objects and the Document
/// cross; host and plugin must agree.
constexpr uint32_t build_flags() {
  uint32_t flags = sizeof(void*) == 8 ? 1u : 0u;
#if defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
  flags |= 2u;
#endif
#if defined(_GLIBCXX_DEBUG)
  flags |= 4u; // debug containers have another layout
#endif
  return flags;
}

} // namespace aam

extern "C" {

/// What a plugin's entry point returns. The host reads `abi_version` first
/// and trusts nothing else when it differs.
struct aam_plugin_v1 {
  uint32_t abi_version;   ///< AAM_FILTER_ABI_VERSION the plugin was built with
  uint32_t aamio_version; ///< AAMIO_VERSION_NUMBER of its headers (major.minor must match the host)
  uint32_t build_flags;   ///< aam::build_flags() of its build
  uint32_t document_size; ///< sizeof(aam::Document) in its build
  const char* name;       ///< plugin name, for messages
  size_t filter_count;
  const aam::Filter* const* filters;
};

/// The one symbol a plugin exports (see AAM_DECLARE_PLUGIN).
typedef const aam_plugin_v1* (*aam_plugin_entry_fn)(void);
}

#define AAM_PLUGIN_ENTRY_SYMBOL "aam_plugin_entry"

/// Declares a plugin's entry point from an array of filters that lives as
/// long as the library: `static const aam::Filter* const kFilters[] = {...};
/// AAM_DECLARE_PLUGIN_TABLE("core", kFilters)`.
#define AAM_DECLARE_PLUGIN_TABLE(plugin_name, filter_array)                                                  \
  extern "C" __attribute__((visibility("default"))) const aam_plugin_v1* aam_plugin_entry(void) {            \
    static const aam_plugin_v1 plugin = {AAM_FILTER_ABI_VERSION,                                             \
                                         AAMIO_VERSION_NUMBER,                                               \
                                         aam::build_flags(),                                                 \
                                         static_cast<uint32_t>(sizeof(aam::Document)),                       \
                                         plugin_name,                                                        \
                                         sizeof(filter_array) / sizeof(filter_array[0]),                     \
                                         filter_array};                                                      \
    return &plugin;                                                                                          \
  }

/// Declares a plugin's entry point: AAM_DECLARE_PLUGIN("core", &weld_filter(), &normals_filter()).
/// Arguments after the name are `const aam::Filter*` that live as long as the library.
#define AAM_DECLARE_PLUGIN(plugin_name, ...)                                                                 \
  namespace {                                                                                                \
  const aam::Filter* const aam_plugin_filters[] = {__VA_ARGS__};                                             \
  }                                                                                                          \
  AAM_DECLARE_PLUGIN_TABLE(plugin_name, aam_plugin_filters)
