// glTF reader, internal: typed JSON access with messages naming the path.
#include "gltf_read_json.h"

#include <cmath>

namespace aam::gltf_read {

std::string describe(const Json& j) {
  switch (j.type()) {
  case Json::value_t::null: return "null";
  case Json::value_t::boolean: return j.get<bool>() ? "true" : "false";
  case Json::value_t::string: {
    std::string s = j.get<std::string>();
    if (s.size() > 40) s = s.substr(0, 40) + "...";
    return "the string \"" + s + "\"";
  }
  case Json::value_t::number_integer:
  case Json::value_t::number_unsigned:
  case Json::value_t::number_float: return j.dump();
  case Json::value_t::array: return "an array";
  case Json::value_t::object: return "an object";
  default: return "a JSON value";
  }
}

const Json* member(const Json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const Json* array_member(const Where& w, const Json& obj, const char* key, const std::string& path) {
  const Json* j = member(obj, key);
  if (j && !j->is_array()) w.expected(path, "an array", describe(*j));
  return j;
}

const Json* object_member(const Where& w, const Json& obj, const char* key, const std::string& path) {
  const Json* j = member(obj, key);
  if (j && !j->is_object()) w.expected(path, "an object", describe(*j));
  return j;
}

namespace {
uint64_t as_uint(const Where& w, const Json& j, const std::string& path) {
  if (j.is_number_unsigned()) return j.get<uint64_t>();
  if (j.is_number_integer()) {
    if (j.get<int64_t>() >= 0) return static_cast<uint64_t>(j.get<int64_t>());
  } else if (j.is_number_float()) {
    // 3.0 is an integer to JSON; 3.5 and -1 are not indices.
    double d = j.get<double>();
    if (d >= 0 && d < 9.0e15 && std::floor(d) == d) return static_cast<uint64_t>(d);
  }
  w.expected(path, "a non-negative integer", describe(j));
}
} // namespace

uint64_t uint_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                     uint64_t fallback) {
  const Json* j = member(obj, key);
  return j ? as_uint(w, *j, path) : fallback;
}

uint64_t required_uint(const Where& w, const Json& obj, const char* key, const std::string& path) {
  const Json* j = member(obj, key);
  if (!j) w.expected(path, "a non-negative integer", "nothing");
  return as_uint(w, *j, path);
}

size_t index_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                    const char* what, size_t count) {
  uint64_t i = required_uint(w, obj, key, path);
  if (i >= count) w.fail(path + ": " + what + " " + std::to_string(i) + " does not exist");
  return static_cast<size_t>(i);
}

double number_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                     double fallback) {
  const Json* j = member(obj, key);
  if (!j) return fallback;
  if (!j->is_number() || !std::isfinite(j->get<double>())) w.expected(path, "a number", describe(*j));
  return j->get<double>();
}

std::string string_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                          const std::string& fallback) {
  const Json* j = member(obj, key);
  if (!j) return fallback;
  if (!j->is_string()) w.expected(path, "a string", describe(*j));
  return j->get<std::string>();
}

size_t top_count(const Json& root, const char* key) {
  const Json* j = member(root, key);
  return j && j->is_array() ? j->size() : 0;
}

} // namespace aam::gltf_read
