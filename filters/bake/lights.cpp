// Light specifications (see lights.h).
#include "lights.h"

#include <aam/aamio.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace aam::filters::baker {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const size_t at = s.find(sep);
    out.push_back(trim(s.substr(0, at)));
    if (at == std::string_view::npos) return out;
    s.remove_prefix(at + 1);
  }
}

bool number(std::string_view s, double* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

/// `n` numbers separated by ','.
bool numbers(std::string_view s, size_t n, double* out) {
  const std::vector<std::string_view> parts = split(s, ',');
  if (parts.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if (!number(parts[i], &out[i])) return false;
  return true;
}

/// Parses one light "A,B,C:V[:R,G,B][:X]" into its fields; "" or the problem.
std::string fields(std::string_view light, const char* what, const char* extra, double xyz[3], double* value,
                   Rgb* color, double* extra_value) {
  const std::vector<std::string_view> parts = split(light, ':');
  const std::string who = std::string(what) + " '" + std::string(light) + "'";
  if (parts.size() < 2 || parts.size() > 4)
    return who + ": expected " +
           (std::string(what) == "sun" ? "DX,DY,DZ:E[:R,G,B][:ANGLE]" : "X,Y,Z:I[:R,G,B][:RADIUS]");
  if (!numbers(parts[0], 3, xyz)) return who + ": expected three numbers before the first ':'";
  if (!number(parts[1], value) || *value < 0) return who + ": expected a number >= 0 after the first ':'";
  *color = {1, 1, 1};
  *extra_value = 0;
  size_t next = 2;
  if (parts.size() > next && parts[next].find(',') != std::string_view::npos) {
    double c[3];
    if (!numbers(parts[next], 3, c) || c[0] < 0 || c[1] < 0 || c[2] < 0)
      return who + ": expected a colour R,G,B of numbers >= 0";
    *color = {c[0], c[1], c[2]};
    ++next;
  }
  if (parts.size() > next) {
    if (!number(parts[next], extra_value) || *extra_value < 0)
      return who + ": expected the " + extra + " (a number >= 0) last";
    ++next;
  }
  if (parts.size() > next) return who + ": too many fields";
  return {};
}

} // namespace

std::string parse_suns(std::string_view text, std::vector<Sun>* out) {
  if (trim(text).empty()) return {};
  for (std::string_view light : split(text, ';')) {
    if (light.empty()) continue;
    double dir[3], e, angle;
    Rgb color;
    if (std::string p = fields(light, "sun", "angle in degrees", dir, &e, &color, &angle); !p.empty())
      return p;
    const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (!(len > 0)) return "sun '" + std::string(light) + "': the direction is 0,0,0";
    if (angle > 45) return "sun '" + std::string(light) + "': the angle must be in 0..45 degrees";
    Sun s;
    for (int k = 0; k < 3; ++k)
      s.dir[k] = dir[k] / len;
    s.irradiance = {e * color.r, e * color.g, e * color.b};
    s.angle_radians = angle * kPi / 180;
    out->push_back(s);
  }
  return {};
}

std::string parse_points(std::string_view text, std::vector<PointLight>* out) {
  if (trim(text).empty()) return {};
  for (std::string_view light : split(text, ';')) {
    if (light.empty()) continue;
    double pos[3], i, radius;
    Rgb color;
    if (std::string p = fields(light, "point", "radius", pos, &i, &color, &radius); !p.empty()) return p;
    PointLight l;
    for (int k = 0; k < 3; ++k)
      l.pos[k] = pos[k];
    l.intensity = {i * color.r, i * color.g, i * color.b};
    l.radius = radius;
    out->push_back(l);
  }
  return {};
}

namespace {

using Json = nlohmann::json;

/// What a value is, for "expected X, found Y".
std::string found(const Json& j) {
  if (j.is_array()) return "an array of " + std::to_string(j.size());
  if (j.is_number()) return j.dump();
  if (j.is_string()) return "a string";
  if (j.is_object()) return "an object";
  return j.type_name();
}

std::string vec(const Json& j, const std::string& where, size_t n, double* out, bool non_negative) {
  const std::string expected =
      ": expected an array of " + std::to_string(n) + (non_negative ? " numbers >= 0" : " numbers");
  if (!j.is_array() || j.size() != n) return where + expected + ", found " + found(j);
  for (size_t i = 0; i < n; ++i) {
    if (!j[i].is_number())
      return where + expected + ", found " + found(j[i]) + " at [" + std::to_string(i) + "]";
    out[i] = j[i].get<double>();
    if (!std::isfinite(out[i]) || (non_negative && out[i] < 0))
      return where + expected + ", found " + j[i].dump() + " at [" + std::to_string(i) + "]";
  }
  return {};
}

std::string scalar(const Json& j, const std::string& where, double* out) {
  if (!j.is_number() || !std::isfinite(j.get<double>()) || j.get<double>() < 0)
    return where + ": expected a number >= 0, found " + found(j);
  *out = j.get<double>();
  return {};
}

/// The first of `keys` that `o` lacks, as a message ("" if none).
std::string missing(const Json& o, std::initializer_list<const char*> keys, const std::string& where) {
  for (const char* k : keys)
    if (!o.contains(k)) return where + ": missing \"" + std::string(k) + "\"";
  return {};
}

/// LINE:COL of a byte offset, for syntax errors.
std::string line_column(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, start = 0;
  for (size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++line;
      start = i + 1;
    }
  return std::to_string(line) + ":" + std::to_string(offset - start + 1);
}

std::string unknown(const Json& o, std::initializer_list<const char*> keys, const std::string& where) {
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool known = false;
    for (const char* k : keys)
      known = known || it.key() == k;
    if (!known) return where + ": unknown key '" + it.key() + "'";
  }
  return {};
}

} // namespace

Status read_lights_file(const std::string& path, Lights* lights) {
  std::string why;
  std::optional<std::string> text = read_bytes(path, &why);
  if (!text) return Status::io(path + ": cannot read the lights file: " + why);
  Json root;
  try {
    root = Json::parse(*text, nullptr, true, true);
  } catch (const Json::parse_error& e) {
    // nlohmann's text repeats the position; keep what follows it.
    std::string what = e.what();
    size_t at = what.find("column ");
    at = at == std::string::npos ? std::string::npos : what.find(": ", at);
    return Status::invalid(path + ":" + line_column(*text, e.byte > 0 ? e.byte - 1 : 0) + ": " +
                           (at == std::string::npos ? what : what.substr(at + 2)));
  } catch (const Json::exception& e) {
    return Status::invalid(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  auto bad = [&](const std::string& problem) { return Status::invalid(path + ": " + problem); };
  if (!root.is_object()) return bad("expected a JSON object, found " + found(root));
  if (std::string u = unknown(root, {"schema", "suns", "points", "sky"}, "lights"); !u.empty()) return bad(u);
  if (!root.contains("schema") || root["schema"] != "aamopt-lights/1")
    return bad("expected \"schema\": \"aamopt-lights/1\"");
  if (root.contains("suns")) {
    if (!root["suns"].is_array()) return bad("suns: expected an array, found " + found(root["suns"]));
    for (size_t i = 0; i < root["suns"].size(); ++i) {
      const Json& s = root["suns"][i];
      const std::string where = "suns[" + std::to_string(i) + "]";
      if (!s.is_object()) return bad(where + ": expected an object, found " + found(s));
      if (std::string u = unknown(s, {"direction", "irradiance", "color", "angle"}, where); !u.empty())
        return bad(u);
      Sun sun;
      double dir[3] = {0, 0, 0}, e = 0, c[3] = {1, 1, 1}, angle = 0;
      if (std::string m = missing(s, {"direction", "irradiance"}, where); !m.empty()) return bad(m);
      if (std::string p = vec(s["direction"], where + ": direction", 3, dir, false); !p.empty())
        return bad(p);
      if (std::string p = scalar(s["irradiance"], where + ": irradiance", &e); !p.empty()) return bad(p);
      if (s.contains("color"))
        if (std::string p = vec(s["color"], where + ": color", 3, c, true); !p.empty()) return bad(p);
      if (s.contains("angle"))
        if (std::string p = scalar(s["angle"], where + ": angle", &angle); !p.empty()) return bad(p);
      const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      if (!(len > 0)) return bad(where + ": direction is 0,0,0");
      if (angle > 45) return bad(where + ": angle must be in 0..45 degrees");
      for (int k = 0; k < 3; ++k)
        sun.dir[k] = dir[k] / len;
      sun.irradiance = {e * c[0], e * c[1], e * c[2]};
      sun.angle_radians = angle * kPi / 180;
      lights->suns.push_back(sun);
    }
  }
  if (root.contains("points")) {
    if (!root["points"].is_array()) return bad("points: expected an array, found " + found(root["points"]));
    for (size_t i = 0; i < root["points"].size(); ++i) {
      const Json& p = root["points"][i];
      const std::string where = "points[" + std::to_string(i) + "]";
      if (!p.is_object()) return bad(where + ": expected an object, found " + found(p));
      if (std::string u = unknown(p, {"position", "intensity", "color", "radius"}, where); !u.empty())
        return bad(u);
      if (std::string m = missing(p, {"position", "intensity"}, where); !m.empty()) return bad(m);
      PointLight l;
      double pos[3], in = 0, c[3] = {1, 1, 1}, radius = 0;
      if (std::string q = vec(p["position"], where + ": position", 3, pos, false); !q.empty()) return bad(q);
      if (std::string q = scalar(p["intensity"], where + ": intensity", &in); !q.empty()) return bad(q);
      if (p.contains("color"))
        if (std::string q = vec(p["color"], where + ": color", 3, c, true); !q.empty()) return bad(q);
      if (p.contains("radius"))
        if (std::string q = scalar(p["radius"], where + ": radius", &radius); !q.empty()) return bad(q);
      for (int k = 0; k < 3; ++k)
        l.pos[k] = pos[k];
      l.intensity = {in * c[0], in * c[1], in * c[2]};
      l.radius = radius;
      lights->points.push_back(l);
    }
  }
  if (root.contains("sky")) {
    double c[3];
    if (std::string p = vec(root["sky"], "sky", 3, c, true); !p.empty()) return bad(p);
    lights->sky = {lights->sky.r + c[0], lights->sky.g + c[1], lights->sky.b + c[2]};
  }
  return Status::success();
}

} // namespace aam::filters::baker
