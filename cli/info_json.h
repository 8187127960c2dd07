// A document described as JSON: the shape of `aamopt info --json`
// (documented key by key in docs/cli.md).
#pragma once

#include "input.h"

#include <aam/aamio.h>

#include <nlohmann/json.hpp>

#include <vector>

namespace aam::cli {

/// Version of the JSON shape, the value of its "schema" key. Adding keys
/// keeps the version; renaming, removing or retyping one bumps it.
inline constexpr const char* kInfoSchema = "aamopt-info/1";

/// The whole `info --json` document. `textures` comes from
/// check_textures; `diagnostics` are the reader's (warnings).
nlohmann::ordered_json info_json(const Document& doc, const std::vector<CheckedTexture>& textures,
                                 const std::vector<Diagnostic>& diagnostics);

} // namespace aam::cli
