// Filters, parameters and runs as JSON: the shapes of `aamopt filters
// --json`, `aamopt help FILTER --json` and the `--json REPORT` of `optimize`
// and `run` (documented in docs/cli.md). Values use their natural JSON
// types, the same ones a pipeline file takes.
#pragma once

#include <aam/host/filter_registry.h>
#include <aam/host/run.h>

#include <aam/filter.h>

#include <nlohmann/json.hpp>

namespace aam::host {

/// bool, integer, number, string, or [r, g, b].
nlohmann::ordered_json param_value_json(const ParamValue& value);

/// integer, number (null when not finite) or string.
nlohmann::ordered_json output_value_json(const OutputValue& value);

/// {"id", "name", "category", "description", "plugin", "library",
///  "params": [{"name", "type", "label", "help", "default", "min", "max", "choices"}],
///  "outputs": [{"name", "help"}]}
/// `min`/`max` are null when unbounded or meaningless for the type,
/// `choices` null except for enums.
nlohmann::ordered_json filter_json(const RegisteredFilter& filter);

/// {"filter", "plugin", "params": {name: value, ...}, "status", "message",
///  "summary", "outputs": {name: value, ...}}; `status` is "ok", "failed" or
/// "cancelled", `message` null when ok.
nlohmann::ordered_json step_run_json(const StepRun& step);

} // namespace aam::host
