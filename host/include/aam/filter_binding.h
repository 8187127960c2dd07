// Declaring a filter once (aamio::filter, header only).
//
// A filter is a plain function on the document with an options struct and a
// report struct, as in glTF-Transform and meshoptimizer:
//
//   Status weld(Document& doc, const WeldOptions& options, WeldReport* report, Progress* progress);
//
// Its binding says, once per parameter, which member of the options struct a
// parameter name stands for, with its type, range, label and help (the
// default is the member's initializer in the struct), and once per output
// which member of the report a named value comes from. From that one table
// come the FilterInfo the host lists and checks values against, the unpacking
// of a ParamSet into the options struct, the named outputs of a run and the
// documentation (`aamopt help`, docs/filters.md). A name is written in one
// place, bound to a member the compiler checks: no lookup by a string that
// a typo could break at run time.
//
//   const Filter& weld_filter() {
//     static const FilterBinding<WeldOptions, WeldReport> filter{
//         {"weld", "Weld vertices", FilterCategory::Cleaning, "Merges vertices ..."},
//         ParamTable<WeldOptions>()
//             .percentage("tolerance", &WeldOptions::tolerance, "Tolerance", "Largest distance ...", 0, 100)
//             .flag("merge_tex_coords", &WeldOptions::merge_tex_coords, "Merge texture vertices", "..."),
//         OutputTable<WeldReport>()
//             .count("vertices_merged", &WeldReport::vertices_merged, "Vertices that joined another."),
//         weld, weld_summary};
//     return filter;
//   }
#pragma once

#include <aam/filter.h>

#include <cassert>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace aam {

/// The parameters of a filter, each bound to a member of `Options`.
/// Builder methods return *this, so a table is one expression. Parameters
/// are listed (and shown) in the order they are added.
///
/// Must: Options is default-constructible, and its default member values are
/// the parameters' defaults (each default must be in its range or among its
/// choices; the host refuses a filter whose default it would refuse from a
/// user). Integer ranges must fit the member's type.
template <class Options> class ParamTable {
public:
  /// A bool member: `true`/`false`.
  ParamTable& flag(std::string_view name, bool Options::*member, std::string_view label,
                   std::string_view help) {
    ParamSpec spec = make(name, ParamType::Bool, label, help);
    entries_.push_back({std::move(spec),
                        [member](Options& o, const ParamValue& v) { o.*member = std::get<bool>(v); },
                        [member](const Options& o) { return ParamValue{o.*member}; }});
    return *this;
  }

  /// An integer member of any integral type, in min..max (inclusive).
  template <class Int>
  ParamTable& integer(std::string_view name, Int Options::*member, std::string_view label,
                      std::string_view help, int64_t min, int64_t max) {
    static_assert(std::is_integral_v<Int> && !std::is_same_v<Int, bool>,
                  "integer() binds an integral member");
    ParamSpec spec = make(name, ParamType::Int, label, help);
    spec.min = static_cast<double>(min);
    spec.max = static_cast<double>(max);
    entries_.push_back(
        {std::move(spec),
         [member](Options& o, const ParamValue& v) { o.*member = static_cast<Int>(std::get<int64_t>(v)); },
         [member](const Options& o) { return ParamValue{static_cast<int64_t>(o.*member)}; }});
    return *this;
  }

  /// A floating-point member, in min..max (inclusive; infinities for no bound).
  template <class Real>
  ParamTable& number(std::string_view name, Real Options::*member, std::string_view label,
                     std::string_view help, double min, double max) {
    return real(ParamType::Float, name, member, label, help, min, max);
  }

  /// A floating-point member holding a percentage of the bounding-box
  /// diagonal (document_diagonal): 1.0 means 1 %. Text values may end in '%'.
  template <class Real>
  ParamTable& percentage(std::string_view name, Real Options::*member, std::string_view label,
                         std::string_view help, double min, double max) {
    return real(ParamType::Percentage, name, member, label, help, min, max);
  }

  /// An enum member (or any member type with ==), named by `choices`: each
  /// pair is a snake_case name and the value it stands for.
  template <class E>
  ParamTable& choice(std::string_view name, E Options::*member, std::string_view label, std::string_view help,
                     std::vector<std::pair<std::string, E>> choices) {
    ParamSpec spec = make(name, ParamType::Enum, label, help);
    for (const auto& c : choices)
      spec.choices.push_back(c.first);
    entries_.push_back({std::move(spec),
                        [member, choices](Options& o, const ParamValue& v) {
                          for (const auto& c : choices)
                            if (c.first == std::get<std::string>(v)) o.*member = c.second;
                        },
                        [member, choices](const Options& o) {
                          for (const auto& c : choices)
                            if (c.second == o.*member) return ParamValue{c.first};
                          // note: a value without a name; the host refuses a
                          // default that is not among the choices.
                          return ParamValue{std::string()};
                        }});
    return *this;
  }

  /// A std::string member holding free text.
  ParamTable& text(std::string_view name, std::string Options::*member, std::string_view label,
                   std::string_view help) {
    return string_like(ParamType::String, name, member, label, help);
  }

  /// A std::string member holding a file path (passed as written).
  ParamTable& path(std::string_view name, std::string Options::*member, std::string_view label,
                   std::string_view help) {
    return string_like(ParamType::FilePath, name, member, label, help);
  }

  /// A Color member, components in 0..1.
  ParamTable& color(std::string_view name, Color Options::*member, std::string_view label,
                    std::string_view help) {
    ParamSpec spec = make(name, ParamType::Color, label, help);
    entries_.push_back({std::move(spec),
                        [member](Options& o, const ParamValue& v) { o.*member = std::get<Color>(v); },
                        [member](const Options& o) { return ParamValue{o.*member}; }});
    return *this;
  }

  /// A rule across parameters (Filter::check): returns "" when `options`
  /// make sense together, else one line without the filter id. Rules run in
  /// the order added; the first complaint is returned.
  ParamTable& rule(std::string (*check)(const Options& options)) {
    rules_.push_back(check);
    return *this;
  }

  /// The parameters as the host sees them, each default read from Options{}.
  std::vector<ParamSpec> specs() const {
    const Options defaults{};
    std::vector<ParamSpec> out;
    out.reserve(entries_.size());
    for (const Entry& e : entries_) {
      out.push_back(e.spec);
      out.back().default_value = e.load(defaults);
    }
    return out;
  }

  /// The options a ParamSet made for these specs stands for: each value
  /// stored into its member; a parameter the set lacks keeps its default.
  Options unpack(const ParamSet& params) const {
    Options options{};
    const auto& values = params.values();
    for (size_t i = 0; i < entries_.size(); ++i) {
      // note: a ParamSet holds its values in the FilterInfo's order, which
      // is this table's; the name check keeps a foreign set harmless.
      if (i < values.size() && values[i].first == entries_[i].spec.name)
        entries_[i].store(options, values[i].second);
      else
        assert(false && "ParamTable::unpack: a ParamSet made for another filter");
    }
    return options;
  }

  /// The first rule's complaint about `options`, or "".
  std::string check(const Options& options) const {
    for (auto rule : rules_)
      if (std::string problem = rule(options); !problem.empty()) return problem;
    return {};
  }

private:
  struct Entry {
    ParamSpec spec;
    std::function<void(Options&, const ParamValue&)> store;
    std::function<ParamValue(const Options&)> load;
  };

  static ParamSpec make(std::string_view name, ParamType type, std::string_view label,
                        std::string_view help) {
    ParamSpec spec;
    spec.name = std::string(name);
    spec.type = type;
    spec.label = std::string(label);
    spec.help = std::string(help);
    return spec;
  }

  template <class Real>
  ParamTable& real(ParamType type, std::string_view name, Real Options::*member, std::string_view label,
                   std::string_view help, double min, double max) {
    static_assert(std::is_floating_point_v<Real>, "number() and percentage() bind a floating-point member");
    ParamSpec spec = make(name, type, label, help);
    spec.min = min;
    spec.max = max;
    entries_.push_back(
        {std::move(spec),
         [member](Options& o, const ParamValue& v) { o.*member = static_cast<Real>(std::get<double>(v)); },
         [member](const Options& o) { return ParamValue{static_cast<double>(o.*member)}; }});
    return *this;
  }

  ParamTable& string_like(ParamType type, std::string_view name, std::string Options::*member,
                          std::string_view label, std::string_view help) {
    ParamSpec spec = make(name, type, label, help);
    entries_.push_back({std::move(spec),
                        [member](Options& o, const ParamValue& v) { o.*member = std::get<std::string>(v); },
                        [member](const Options& o) { return ParamValue{o.*member}; }});
    return *this;
  }

  std::vector<Entry> entries_;
  std::vector<std::string (*)(const Options&)> rules_;
};

/// The outputs of a filter, each bound to a member of `Report` (or computed
/// from it), in report order.
template <class Report> class OutputTable {
public:
  /// An integral member, reported as an integer.
  template <class Int> OutputTable& count(std::string_view name, Int Report::*member, std::string_view help) {
    static_assert(std::is_integral_v<Int>, "count() binds an integral member");
    return add(name, help,
               [member](const Report& r) { return OutputValue{static_cast<int64_t>(r.*member)}; });
  }

  /// A floating-point member, reported as a number.
  template <class Real>
  OutputTable& number(std::string_view name, Real Report::*member, std::string_view help) {
    static_assert(std::is_floating_point_v<Real>, "number() binds a floating-point member");
    return add(name, help, [member](const Report& r) { return OutputValue{static_cast<double>(r.*member)}; });
  }

  /// A std::string member, reported as text.
  OutputTable& text(std::string_view name, std::string Report::*member, std::string_view help) {
    return add(name, help, [member](const Report& r) { return OutputValue{r.*member}; });
  }

  /// A value computed from the report (a distance from a fraction, a mode
  /// name from a flag).
  OutputTable& computed(std::string_view name, std::string_view help, OutputValue (*value)(const Report&)) {
    return add(name, help, [value](const Report& r) { return value(r); });
  }

  std::vector<OutputSpec> specs() const {
    std::vector<OutputSpec> out;
    for (const Entry& e : entries_)
      out.push_back(e.spec);
    return out;
  }

  std::vector<FilterOutput> outputs(const Report& report) const {
    std::vector<FilterOutput> out;
    out.reserve(entries_.size());
    for (const Entry& e : entries_)
      out.push_back({e.spec.name, e.value(report)});
    return out;
  }

private:
  struct Entry {
    OutputSpec spec;
    std::function<OutputValue(const Report&)> value;
  };

  OutputTable& add(std::string_view name, std::string_view help,
                   std::function<OutputValue(const Report&)> value) {
    entries_.push_back({OutputSpec{std::string(name), std::string(help)}, std::move(value)});
    return *this;
  }

  std::vector<Entry> entries_;
};

/// Who a filter is, for people and scripts (see FilterInfo).
struct FilterDescription {
  std::string_view id;
  std::string_view name;
  FilterCategory category = FilterCategory::Cleaning;
  std::string_view description;
};

/// Whether a report carries files to write beside the document: a member
/// `std::vector<FilterFile> files` (FilterResult::files), which apply()
/// moves into the result.
template <class Report, class = void> struct has_files : std::false_type {};
template <class Report>
struct has_files<Report, std::void_t<decltype(std::declval<Report&>().files)>>
    : std::is_same<std::decay_t<decltype(std::declval<Report&>().files)>, std::vector<FilterFile>> {};

/// A Filter made from its function and its two tables: apply() unpacks the
/// ParamSet into Options, calls `run`, and on success returns the outputs
/// of the report and the one-line `summary`; check() runs the table's rules.
/// Stateless, so one object serves every run from any thread.
template <class Options, class Report> class FilterBinding final : public Filter {
public:
  using Run = Status (*)(Document& doc, const Options& options, Report* report, Progress* progress);
  using Summary = std::string (*)(const Options& options, const Report& report);

  FilterBinding(FilterDescription description, ParamTable<Options> params, OutputTable<Report> outputs,
                Run run, Summary summary)
      : params_(std::move(params)), outputs_(std::move(outputs)), run_(run), summary_(summary) {
    info_.id = std::string(description.id);
    info_.name = std::string(description.name);
    info_.category = description.category;
    info_.description = std::string(description.description);
    info_.params = params_.specs();
    info_.outputs = outputs_.specs();
  }

  const FilterInfo& info() const override { return info_; }

  std::string check(const ParamSet& params) const override { return params_.check(params_.unpack(params)); }

  FilterResult apply(Document& doc, const ParamSet& params, Progress& progress) const override {
    const Options options = params_.unpack(params);
    Report report{};
    FilterResult result;
    result.status = run_(doc, options, &report, &progress);
    if (!result.status.ok()) return result;
    result.outputs = outputs_.outputs(report);
    result.summary = summary_(options, report);
    if constexpr (has_files<Report>::value) result.files = std::move(report.files);
    return result;
  }

  /// The table, for callers that build options from parameter values.
  const ParamTable<Options>& params() const { return params_; }

private:
  FilterInfo info_;
  ParamTable<Options> params_;
  OutputTable<Report> outputs_;
  Run run_;
  Summary summary_;
};

} // namespace aam
