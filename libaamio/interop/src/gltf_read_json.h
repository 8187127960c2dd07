// glTF reader, internal: errors and typed access to the JSON document.
//
// The reader's parts throw GltfReadError with the whole message line
// ("FILE: meshes[0].primitives[1].attributes.POSITION: accessor 7 does not
// exist"); read_gltf catches it and returns InvalidInput. Exceptions keep
// the many checks one line each; none escapes read_gltf.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace aam::gltf_read {

using Json = nlohmann::json;

struct GltfReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Valid glTF the reader does not take (points, lines, sparse accessors,
/// morph targets, a required extension it lacks): Status::unsupported.
struct GltfUnsupportedError : GltfReadError {
  using GltfReadError::GltfReadError;
};

/// Context shared by the parts: the file name used in messages.
struct Where {
  std::string file;
  [[noreturn]] void fail(const std::string& what) const { throw GltfReadError(line(what)); }
  [[noreturn]] void unsupported(const std::string& what) const { throw GltfUnsupportedError(line(what)); }
  /// The message as one line: names and strings from the file may hold
  /// control characters.
  std::string line(const std::string& what) const {
    std::string m = file + ": " + what;
    for (char& c : m)
      if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    return m;
  }
  /// "FILE: PATH: expected X, found Y".
  [[noreturn]] void expected(const std::string& path, const std::string& x, const std::string& y) const {
    fail(path + ": expected " + x + ", found " + y);
  }
};

/// What a JSON value is, for "found ..." (with short values shown).
std::string describe(const Json& j);

/// Member `key` of object `obj`, or nullptr when absent (obj must be an object).
const Json* member(const Json& obj, const char* key);

/// The array / object at obj[key] (absent: nullptr); anything else is an error.
const Json* array_member(const Where& w, const Json& obj, const char* key, const std::string& path);
const Json* object_member(const Where& w, const Json& obj, const char* key, const std::string& path);

/// A non-negative integer (JSON number with no fraction) at obj[key], or
/// `fallback` when absent.
uint64_t uint_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                     uint64_t fallback);
/// As uint_member but required.
uint64_t required_uint(const Where& w, const Json& obj, const char* key, const std::string& path);
/// An index into the top-level array `array_name` (which has `count` entries).
size_t index_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                    const char* what, size_t count);
/// A finite number at obj[key], or `fallback`.
double number_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                     double fallback);
/// A string at obj[key], or `fallback`.
std::string string_member(const Where& w, const Json& obj, const char* key, const std::string& path,
                          const std::string& fallback);

/// The number of entries of the top-level array `key` (0 when absent).
size_t top_count(const Json& root, const char* key);

} // namespace aam::gltf_read
