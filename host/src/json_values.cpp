// JSON numbers (see json_values.h).
#include <aam/host/json_values.h>

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace aam::host {

nlohmann::ordered_json json_number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json json_float(float value) {
  if (!std::isfinite(value)) return nullptr;
  // note: the shortest float text, parsed as a double, is the double whose
  // shortest text is that same string, so nlohmann prints it unchanged.
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf - 1, value);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

std::string json_text(const nlohmann::ordered_json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

} // namespace aam::host
