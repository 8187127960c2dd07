// LOD chain helpers (see lod_chain.h).
#include "lod_chain.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace aam::cli {

std::optional<std::vector<double>> parse_lod_ratios(const std::string& text, std::string* error) {
  std::vector<double> ratios;
  size_t start = 0;
  while (true) {
    size_t comma = text.find(',', start);
    std::string piece = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!piece.empty() && piece.front() == ' ')
      piece.erase(piece.begin());
    while (!piece.empty() && piece.back() == ' ')
      piece.pop_back();
    bool percent = !piece.empty() && piece.back() == '%';
    if (percent) piece.pop_back();
    char* end = nullptr;
    errno = 0;
    double r = piece.empty() ? NAN : std::strtod(piece.c_str(), &end);
    if (piece.empty() || errno != 0 || end != piece.c_str() + piece.size() || !std::isfinite(r)) {
      *error = fmt::format("expected ratios like 0.5,0.25,0.1, got '{}'", text);
      return std::nullopt;
    }
    if (percent) r /= 100;
    if (!(r > 0 && r <= 1)) {
      *error = fmt::format("each ratio must be in (0, 1] (a fraction of the triangles), got {}{}", piece,
                           percent ? "%" : "");
      return std::nullopt;
    }
    if (!ratios.empty() && !(r < ratios.back())) {
      *error = fmt::format("ratios must decrease (each level is made from the previous one), got {} after {}",
                           r, ratios.back());
      return std::nullopt;
    }
    ratios.push_back(r);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return ratios;
}

std::optional<LodRequest> make_lod_request(const std::string& ratios, const std::string& params,
                                           const host::FilterRegistry& registry,
                                           std::vector<host::Step> finish, std::string* error) {
  std::string problem;
  std::optional<std::vector<double>> parsed = parse_lod_ratios(ratios, &problem);
  if (!parsed) {
    *error = "--simplify " + ratios + ": " + problem;
    return std::nullopt;
  }
  const std::string flag = params.empty() ? "--simplify" : "--simplify-params " + params;
  // The keys given (a piece without '=' continues a value, as parse_step reads it).
  for (size_t start = 0; start <= params.size();) {
    const size_t comma = params.find(',', start);
    const std::string piece =
        params.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (size_t eq = piece.find('='); eq != std::string::npos) {
      std::string key = piece.substr(0, eq);
      key.erase(0, key.find_first_not_of(" \t"));
      key.erase(key.find_last_not_of(" \t") + 1);
      if (key == "ratio" || key == "target_triangles") {
        *error = flag + ": " + key + " is set per level from --simplify";
        return std::nullopt;
      }
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::optional<host::Step> step = host::parse_step(
      params.empty() ? std::string(kSimplifyFilter) : std::string(kSimplifyFilter) + ":" + params, registry,
      &problem);
  if (!step) {
    *error = flag + ": " + problem;
    return std::nullopt;
  }
  return LodRequest{std::move(*parsed), std::move(*step), std::move(finish)};
}

std::string lod_file(const std::string& out, size_t level) {
  namespace fs = std::filesystem;
  fs::path p(out);
  const std::string suffix = fmt::format("_lod{}", level);
  // note: path::extension() of "scene" and of ".scene" is empty, and the
  // dots of directories ("b.v2/scene") never count.
  const std::string ext = p.extension().string();
  if (ext.empty() || ext == ".") return out + suffix + ".aam";
  fs::path file = p.stem().string() + suffix + ext;
  return (p.parent_path() / file).string();
}

size_t lod_target(double ratio, size_t base_triangles) {
  const double t = std::round(ratio * static_cast<double>(base_triangles));
  return std::max<size_t>(1, static_cast<size_t>(t));
}

std::string lod_step(const host::Step& simplify, size_t target, size_t current_triangles, host::Step* out) {
  *out = simplify;
  const FilterInfo& info = simplify.info();
  const bool has_target = info.find_param("target_triangles") != nullptr;
  const bool has_ratio = info.find_param("ratio") != nullptr;
  if (!has_target && !has_ratio)
    return fmt::format("{}: the filter has neither a target_triangles nor a ratio parameter", info.id);
  if (has_target)
    if (std::string p = out->params.set(info, "target_triangles", ParamValue{static_cast<int64_t>(target)});
        !p.empty())
      return p;
  if (has_ratio) {
    double ratio =
        current_triangles == 0 ? 1.0 : static_cast<double>(target) / static_cast<double>(current_triangles);
    // note: with an absolute target too, a ratio a little above it leaves
    // the exact count to the target; alone, it must be the target itself.
    if (has_target) ratio = std::nextafter(ratio, 2.0);
    ratio = std::min(ratio, 1.0);
    if (std::string p = out->params.set(info, "ratio", ParamValue{ratio}); !p.empty()) return p;
  }
  return {};
}

} // namespace aam::cli
