// A document described as JSON: the shape of `aamopt info --json`
// (documented key by key in docs/cli.md), reusable by later commands'
// reports.
#pragma once

#include "input.h"

#include <aam/aamio.h>

#include <nlohmann/json.hpp>

#include <vector>

namespace aam::cli {

/// Version of the JSON shape, the value of its "schema" key. Adding keys
/// keeps the version; renaming, removing or retyping one bumps it.
inline constexpr const char* kInfoSchema = "aamopt-info/1";

/// Bounding box of a set of positions.
struct Box {
  Vec3 min{}, max{};
  bool empty = true;
  void add(const Vec3& p);
  void add(const Box& b);
};

/// The box of an object's frame-0 positions, as stored (no TM applied).
Box object_box(const Object& object);

/// The whole `info --json` document. `textures` comes from
/// texture_references; `diagnostics` are the reader's (warnings).
nlohmann::ordered_json info_json(const Document& doc, const std::vector<TextureRef>& textures,
                                 const std::vector<Diagnostic>& diagnostics);

/// A float as JSON with the shortest decimal text that reads back to the
/// same float (0.7071f gives 0.7071, not 0.70709997415542603).
nlohmann::ordered_json json_float(float value);

} // namespace aam::cli
