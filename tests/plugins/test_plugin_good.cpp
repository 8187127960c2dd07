// Test plugin "testgood": filters whose effects the host and CLI tests can
// predict exactly, plus filters that fail in each way the host must handle.
#include <aam/filter.h>

#include <csignal>
#include <limits>
#include <stdexcept>

namespace {

using namespace aam;

constexpr double kInf = std::numeric_limits<double>::infinity();

ParamSpec param(std::string name, ParamType type, ParamValue def, double min = -kInf, double max = kInf,
                std::vector<std::string> choices = {}) {
  ParamSpec p;
  p.name = name;
  p.type = type;
  p.label = name;
  p.help = "The " + name + " parameter (test).";
  p.default_value = std::move(def);
  p.min = min;
  p.max = max;
  p.choices = std::move(choices);
  return p;
}

/// test_params: one parameter of each type; outputs each value's text, so a
/// test sees exactly what arrived.
class ParamsFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{
        "test_params",
        "Parameter echo",
        "Changes nothing; reports the value of each parameter as text.",
        FilterCategory::Measure,
        {param("flag", ParamType::Bool, false), param("count", ParamType::Int, int64_t{3}, 1, 10),
         param("ratio", ParamType::Float, 0.5, 0, 1), param("tolerance", ParamType::Percentage, 1.0, 0, 100),
         param("mode", ParamType::Enum, std::string("fast"), -kInf, kInf, {"fast", "exact"}),
         param("label", ParamType::String, std::string()), param("tint", ParamType::Color, Color{1, 1, 1}),
         param("file", ParamType::FilePath, std::string())},
        {}};
    return info;
  }
  FilterResult apply(Document&, const ParamSet& params, Progress&) const override {
    FilterResult r;
    for (const auto& [name, value] : params.values())
      r.add(name, param_value_text(value));
    r.summary = "echoed " + std::to_string(params.values().size()) + " parameters";
    return r;
  }
};

/// test_translate: adds dx to the x of every position (every frame);
/// reports progress per object.
class TranslateFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{"test_translate",
                                 "Translate along x",
                                 "Moves every vertex of every frame by dx along x.",
                                 FilterCategory::Remeshing,
                                 {param("dx", ParamType::Float, 1.0, -1000, 1000)},
                                 {}};
    return info;
  }
  FilterResult apply(Document& doc, const ParamSet& params, Progress& progress) const override {
    FilterResult r;
    const float dx = static_cast<float>(params.get_float("dx"));
    int64_t moved = 0;
    for (size_t i = 0; i < doc.objects.size(); ++i) {
      if (!progress.update(static_cast<double>(i) / static_cast<double>(doc.objects.size()))) {
        r.status = Status::cancelled("test_translate: cancelled");
        return r;
      }
      Object& o = doc.objects[i];
      for (Vec3& p : o.positions)
        p.x += dx;
      for (auto& frame : o.frame_positions)
        for (Vec3& p : frame)
          p.x += dx;
      moved += static_cast<int64_t>(o.positions.size());
    }
    progress.update(1.0);
    r.add("vertices_moved", moved);
    r.add("dx", params.get_float("dx"));
    r.summary = "moved " + std::to_string(moved) + " vertices";
    return r;
  }
};

/// test_progress: reports progress 1000 times and stops as soon as it is
/// told to (Cancelled), counting the reports it made.
class ProgressFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{"test_progress",         "Progress", "Reports progress until cancelled.",
                                 FilterCategory::Measure, {},         {}};
    return info;
  }
  FilterResult apply(Document&, const ParamSet&, Progress& progress) const override {
    FilterResult r;
    for (int i = 1; i <= 1000; ++i)
      if (!progress.update(i / 1000.0)) {
        r.add("reports", int64_t{i});
        r.status = Status::cancelled("test_progress: cancelled at report " + std::to_string(i));
        return r;
      }
    r.add("reports", int64_t{1000});
    r.summary = "reported 1000 times";
    return r;
  }
};

/// test_interrupt: sends itself SIGINT (as Ctrl-C would), then reports
/// progress until told to stop. Only for a host that handles SIGINT.
class InterruptFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{
        "test_interrupt",        "Interrupt", "Raises SIGINT, then waits to be cancelled.",
        FilterCategory::Measure, {},          {}};
    return info;
  }
  FilterResult apply(Document&, const ParamSet&, Progress& progress) const override {
    FilterResult r;
    std::raise(SIGINT);
    for (int i = 1; i <= 1000; ++i)
      if (!progress.update(i / 1000.0)) {
        r.status = Status::cancelled("test_interrupt: cancelled");
        return r;
      }
    r.summary = "was not cancelled";
    return r;
  }
};

/// test_fail: refuses every document.
class FailFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{"test_fail", "Fail", "Refuses every document.", FilterCategory::Cleaning,
                                 {},          {}};
    return info;
  }
  FilterResult apply(Document&, const ParamSet&, Progress&) const override {
    FilterResult r;
    r.status = Status::unsupported("test_fail: refuses every document");
    return r;
  }
};

/// test_throw: throws (which a filter must never do).
class ThrowFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{"test_throw", "Throw", "Throws an exception.", FilterCategory::Cleaning,
                                 {},           {}};
    return info;
  }
  FilterResult apply(Document&, const ParamSet&, Progress&) const override {
    throw std::runtime_error("boom");
  }
};

/// test_break: adds a triangle whose indices are out of range to the first
/// object (which must exist), leaving the document unfit for writing.
class BreakFilter : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info{
        "test_break", "Break", "Leaves the document invalid.", FilterCategory::Cleaning, {}, {}};
    return info;
  }
  FilterResult apply(Document& doc, const ParamSet&, Progress&) const override {
    if (!doc.objects.empty()) {
      Object& o = doc.objects[0];
      const uint32_t n = static_cast<uint32_t>(o.positions.size());
      Group g;
      g.triangles.push_back(Triangle{{n, n, n}, 0});
      o.groups.push_back(g);
    }
    return {};
  }
};

const ParamsFilter kParams;
const TranslateFilter kTranslate;
const ProgressFilter kProgress;
const InterruptFilter kInterrupt;
const FailFilter kFail;
const ThrowFilter kThrow;
const BreakFilter kBreak;

} // namespace

// Listed out of id order on purpose: the registry sorts.
AAM_DECLARE_PLUGIN("testgood", &kTranslate, &kParams, &kProgress, &kInterrupt, &kFail, &kThrow, &kBreak);
