// libFuzzer target for pipeline files and command-line steps (host/):
// parse_pipeline on the input as a pipeline file, and parse_step on it as
// `ID:key=value,...` text, against a registry of the core filters.
//
// Each must succeed or fail cleanly: no crash, no sanitizer report, no
// hang, no exception (an out-of-range number, a deep nesting, bytes that are
// not UTF-8), and a failure is one line (a message without a line break).
// A pipeline that parses holds only steps whose parameters their filter
// accepts (ParamSet::set of each value again, Filter::check of the set).
// A broken promise prints what broke and aborts, which libFuzzer reports as
// a crash with the input saved.
#include "core_filters.h"

#include <aam/host/pipeline.h>
#include <aam/host/plan.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void broken(const char* promise, const std::string& detail) {
  std::fprintf(stderr, "fuzz_pipeline: broken promise: %s\n%s\n", promise, detail.c_str());
  std::abort();
}

const aam::host::FilterRegistry& registry() {
  static const aam::host::FilterRegistry r = [] {
    aam::host::FilterRegistry reg;
#define AAM_CORE_FILTER(id) reg.add(&aam::filters::id##_filter(), "core", "");
#include "core_filters.def"
#undef AAM_CORE_FILTER
    return reg;
  }();
  return r;
}

void check_step(const aam::host::Step& step, const std::string& where) {
  const aam::FilterInfo& info = step.info();
  for (const auto& [name, value] : step.params.values()) {
    aam::ParamSet again = aam::ParamSet::defaults(info);
    if (std::string problem = again.set(info, name, value); !problem.empty())
      broken("an accepted step holds only values its filter accepts", where + ": " + problem);
  }
  if (std::string problem = aam::host::check_params(*step.filter, step.params); !problem.empty())
    broken("an accepted step passes its filter's check", where + ": " + problem);
}

bool one_line(const std::string& s) {
  return !s.empty() && s.find('\n') == std::string::npos;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    aam::host::PipelineError error;
    std::optional<aam::host::Pipeline> pipeline = aam::host::parse_pipeline(text, registry(), &error);
    if (pipeline) {
      for (size_t i = 0; i < pipeline->steps.size(); ++i)
        check_step(pipeline->steps[i], "steps[" + std::to_string(i) + "]");
      if (pipeline->lod) {
        check_step(pipeline->lod->reduce, "lod.reduce");
        if (!aam::host::check_lod_ratios(pipeline->lod->ratios).empty())
          broken("an accepted chain has valid ratios", "");
      }
    } else if (!one_line(error.message)) {
      broken("a refused pipeline gives one line", error.message);
    }
    std::string step_error;
    if (std::optional<aam::host::Step> step = aam::host::parse_step(text, registry(), &step_error))
      check_step(*step, "step");
    else if (!one_line(step_error) && !(text.find('\n') != std::string_view::npos))
      broken("a refused step gives one line", step_error);
  } catch (const std::exception& e) {
    broken("parsing never throws", e.what());
  }
  return 0;
}
