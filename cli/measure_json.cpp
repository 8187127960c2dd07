// The JSON pieces of `compare --json` (see measure_json.h).
#include "measure_json.h"

#include <aam/host/json_values.h>

namespace aam::cli {

using Json = nlohmann::ordered_json;
using host::json_number;

namespace {

Json directed_json(const measure::DirectedDistance& d) {
  Json j = distances_json(measure::SurfaceDistance::of(d));
  j["sample_count"] = d.sample_count;
  j["mean_error_bound"] = json_number(d.mean_error_bound);
  j["rms_error_bound"] = json_number(d.rms_error_bound);
  j["sampled_max"] = json_number(d.sampled_max);
  return j;
}

Json stretch_json(const measure::UvStretch& s) {
  if (!s.present()) return nullptr;
  Json j;
  j["triangle_count"] = s.triangle_count;
  j["degenerate_uv_count"] = s.degenerate_uv_count;
  j["surface_area"] = json_number(s.surface_area);
  j["uv_area"] = json_number(s.uv_area);
  j["l2"] = json_number(s.l2);
  j["l2_normalized"] = json_number(s.l2_normalized);
  j["l2_group_normalized"] = json_number(s.l2_group_normalized);
  j["linf"] = json_number(s.linf);
  return j;
}

} // namespace

Json distances_json(const measure::Distances& d) {
  Json j;
  j["hausdorff"] = json_number(d.hausdorff);
  j["mean"] = json_number(d.mean);
  j["rms"] = json_number(d.rms);
  return j;
}

Json distance_json(const measure::SurfaceDistance& d) {
  Json j;
  j["symmetric"] = distances_json(d.symmetric);
  j["a_to_b"] = directed_json(d.a_to_b);
  j["b_to_a"] = directed_json(d.b_to_a);
  return j;
}

Json fraction_json(const measure::SurfaceDistance& d) {
  Json j;
  j["symmetric"] = distances_json(d.fraction(d.symmetric));
  j["a_to_b"] = distances_json(d.fraction(measure::SurfaceDistance::of(d.a_to_b)));
  j["b_to_a"] = distances_json(d.fraction(measure::SurfaceDistance::of(d.b_to_a)));
  return j;
}

Json uv_stretch_json(const std::array<measure::UvStretch, 2>& a, const std::array<measure::UvStretch, 2>& b) {
  Json layers = Json::array();
  for (int layer = 0; layer < 2; ++layer) {
    const measure::UvStretch &sa = a[layer], &sb = b[layer];
    Json j;
    j["layer"] = layer;
    j["a"] = stretch_json(sa);
    j["b"] = stretch_json(sb);
    // note: l2_normalized is 0 only when nothing was measured (every
    // triangle UV-degenerate); then there is no change to give either.
    const bool both = sa.l2_normalized > 0 && sb.l2_normalized > 0;
    if (both)
      j["change"] = {{"l2_normalized", json_number(sb.l2_normalized - sa.l2_normalized)},
                     {"l2_group_normalized", json_number(sb.l2_group_normalized - sa.l2_group_normalized)}};
    else
      j["change"] = nullptr;
    layers.push_back(j);
  }
  return layers;
}

} // namespace aam::cli
