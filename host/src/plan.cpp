// Running plans and LOD chains (see plan.h).
#include <aam/host/plan.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace aam::host {

namespace {

/// Appends `more` to `into`.
void append(std::vector<StepRun>& into, std::vector<StepRun>&& more) {
  into.insert(into.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
}

std::string number_text(double v) {
  return param_value_text(ParamValue{v});
}

/// Sets `param` of `step` to `value` when the step declares it and leaves
/// it empty.
void fill_in(Step& step, std::string_view param, const std::string& value) {
  if (value.empty()) return;
  const FilterInfo& info = step.info();
  if (!info.find_param(param)) return;
  for (const auto& [name, current] : step.params.values())
    if (name == param && std::get_if<std::string>(&current) && std::get<std::string>(current).empty()) {
      step.params.set(info, param, ParamValue{value});
      return;
    }
}

/// `steps` with kOutputNameParam set to `name` and kInputDirectoryParam to
/// `input_dir` where a step declares them and leaves them empty.
std::vector<Step> named(std::vector<Step> steps, const std::string& name, const std::string& input_dir) {
  for (Step& s : steps) {
    fill_in(s, kOutputNameParam, name);
    fill_in(s, kInputDirectoryParam, input_dir);
  }
  return steps;
}

/// Adds the files of `runs` to `into`, a later one replacing an earlier one
/// of the same name.
void add_files(const std::vector<StepRun>& runs, std::vector<FilterFile>* into) {
  for (const StepRun& r : runs)
    for (const FilterFile& f : r.result.files) {
      auto same =
          std::find_if(into->begin(), into->end(), [&](const FilterFile& g) { return g.name == f.name; });
      if (same != into->end())
        *same = f;
      else
        into->push_back(f);
    }
}

} // namespace

PlanResult run_plan(Document doc, const Plan& plan, RunObserver* observer) {
  PlanResult result;
  RunResult run = run_steps(doc, named(plan.steps, plan.output_name, plan.input_dir), observer);
  result.steps = std::move(run.steps);
  result.status = run.status;
  if (!result.status.ok()) return result;
  std::vector<FilterFile> shared;
  add_files(result.steps, &shared);
  if (!plan.lod) {
    PlanOutput out;
    out.doc = std::move(doc);
    out.files = std::move(shared);
    result.outputs.push_back(std::move(out));
    return result;
  }
  const LodChain& chain = *plan.lod;
  result.chain_triangles = doc.triangle_count();
  for (size_t level = 0; level < chain.ratios.size(); ++level) {
    if (observer) observer->level_started(level, chain.ratios.size());
    PlanOutput out;
    out.level = level;
    out.ratio = chain.ratios[level];
    out.target = lod_target(out.ratio, result.chain_triangles);
    // note: one ratio writes OUT itself, so its files take OUT's name.
    const std::string level_name = plan.output_name.empty() || chain.ratios.size() == 1
                                       ? plan.output_name
                                       : plan.output_name + "_lod" + std::to_string(level);
    Step reduce;
    if (std::string problem = lod_step(chain.reduce, out.target, doc.triangle_count(), &reduce);
        !problem.empty()) {
      result.status = Status::invalid(problem);
      return result;
    }
    reduce = named({reduce}, level_name, plan.input_dir).front();
    // Each level from the previous one's reduced document, before the
    // finishing steps.
    RunResult reduced = run_steps(doc, {reduce}, observer);
    out.steps = std::move(reduced.steps);
    if (!reduced.status.ok()) {
      result.status = reduced.status;
      result.outputs.push_back(std::move(out));
      return result;
    }
    out.missed = missed_target(doc.triangle_count(), out.target);
    if (out.missed && !out.steps.empty())
      for (const FilterOutput& o : out.steps.back().result.outputs)
        if (o.name == kLimitOutput)
          if (const std::string* text = std::get_if<std::string>(&o.value)) out.limit = *text;
    out.doc = doc;
    RunResult finished = run_steps(out.doc, named(chain.finish, level_name, plan.input_dir), observer);
    append(out.steps, std::move(finished.steps));
    out.files = shared;
    add_files(out.steps, &out.files);
    result.outputs.push_back(std::move(out));
    if (!finished.status.ok()) {
      result.status = finished.status;
      return result;
    }
  }
  return result;
}

bool missed_target(size_t triangles, size_t target) {
  return static_cast<double>(triangles) > 1.1 * static_cast<double>(target);
}

std::optional<double> reported_error(const std::vector<StepRun>& steps, std::string_view reducer) {
  for (const StepRun& s : steps) {
    if (s.filter != reducer) continue;
    for (const FilterOutput& out : s.result.outputs)
      if (out.name == "error") {
        if (const double* d = std::get_if<double>(&out.value)) return *d;
        if (const int64_t* i = std::get_if<int64_t>(&out.value)) return static_cast<double>(*i);
      }
  }
  return std::nullopt;
}

std::string check_lod_ratios(const std::vector<double>& ratios) {
  if (ratios.empty()) return "no ratios (give at least one, e.g. 0.5,0.25,0.1)";
  for (size_t i = 0; i < ratios.size(); ++i) {
    const double r = ratios[i];
    if (!(r > 0 && r <= 1))
      return "each ratio must be in (0, 1] (a fraction of the triangles), got " + number_text(r);
    if (i > 0 && !(r < ratios[i - 1]))
      return "ratios must decrease (each level is made from the previous one), got " + number_text(r) +
             " after " + number_text(ratios[i - 1]);
  }
  return {};
}

std::optional<std::vector<double>> parse_lod_ratios(std::string_view text, std::string* error) {
  std::vector<double> ratios;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    std::string piece(
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    while (!piece.empty() && piece.front() == ' ')
      piece.erase(piece.begin());
    while (!piece.empty() && piece.back() == ' ')
      piece.pop_back();
    const bool percent = !piece.empty() && piece.back() == '%';
    if (percent) piece.pop_back();
    char* end = nullptr;
    errno = 0;
    double r = piece.empty() ? NAN : std::strtod(piece.c_str(), &end);
    if (piece.empty() || errno != 0 || end != piece.c_str() + piece.size() || !std::isfinite(r)) {
      *error = "expected ratios like 0.5,0.25,0.1, got '" + std::string(text) + "'";
      return std::nullopt;
    }
    if (percent) {
      if (!(r > 0 && r <= 100)) {
        *error = "each ratio must be in (0, 1] (a fraction of the triangles), got " + piece + "%";
        return std::nullopt;
      }
      r /= 100;
    }
    ratios.push_back(r);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (std::string problem = check_lod_ratios(ratios); !problem.empty()) {
    *error = problem;
    return std::nullopt;
  }
  return ratios;
}

std::string check_reducer(const Step& step, const std::vector<std::string>& given) {
  const FilterInfo& info = step.info();
  if (!info.find_param(kTargetTrianglesParam) && !info.find_param(kRatioParam))
    return info.id + ": has neither a " + std::string(kTargetTrianglesParam) + " nor a " +
           std::string(kRatioParam) + " parameter, so it cannot make the levels of a chain";
  for (const std::string& name : given)
    if (name == kTargetTrianglesParam || name == kRatioParam)
      return info.id + ": " + name + " is set per level from the chain's ratios";
  return {};
}

std::string lod_file(const std::string& out, size_t level) {
  namespace fs = std::filesystem;
  const fs::path p(out);
  const std::string suffix = "_lod" + std::to_string(level);
  // note: path::extension() of "scene" and of ".scene" is empty, and the
  // dots of directories ("b.v2/scene") never count.
  const std::string ext = p.extension().string();
  if (ext.empty() || ext == ".") return out + suffix + ".aam";
  const fs::path file = p.stem().string() + suffix + ext;
  return (p.parent_path() / file).string();
}

size_t lod_target(double ratio, size_t base_triangles) {
  const double t = std::round(ratio * static_cast<double>(base_triangles));
  return std::max<size_t>(1, static_cast<size_t>(t));
}

std::string lod_step(const Step& reduce, size_t target, size_t current_triangles, Step* out) {
  *out = reduce;
  const FilterInfo& info = reduce.info();
  const bool has_target = info.find_param(kTargetTrianglesParam) != nullptr;
  const bool has_ratio = info.find_param(kRatioParam) != nullptr;
  if (!has_target && !has_ratio) return check_reducer(reduce, {});
  if (has_target)
    if (std::string p =
            out->params.set(info, kTargetTrianglesParam, ParamValue{static_cast<int64_t>(target)});
        !p.empty())
      return p;
  if (has_ratio) {
    double ratio =
        current_triangles == 0 ? 1.0 : static_cast<double>(target) / static_cast<double>(current_triangles);
    // note: with an absolute target too, a ratio a little above it leaves
    // the exact count to the target; alone, it must be the target itself.
    if (has_target) ratio = std::nextafter(ratio, 2.0);
    ratio = std::min(ratio, 1.0);
    if (std::string p = out->params.set(info, kRatioParam, ParamValue{ratio}); !p.empty()) return p;
  }
  return {};
}

} // namespace aam::host
