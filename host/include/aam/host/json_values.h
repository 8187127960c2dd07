// Numbers as JSON for every report aamopt writes: JSON has no NaN or
// infinity, and a float must print as its own shortest text.
#pragma once

#include <nlohmann/json.hpp>

namespace aam::host {

/// A number, or null when it is not finite.
nlohmann::ordered_json json_number(double value);

/// A float as the double whose shortest text is the float's shortest text
/// (0.1f gives 0.1, not 0.10000000149011612); null when not finite.
nlohmann::ordered_json json_float(float value);

/// The text of `j` (indented by `indent` spaces, -1 for one line). Strings
/// that are not valid UTF-8 (a Latin-1 material name, a file name in another
/// encoding) have each invalid byte replaced by U+FFFD: JSON output never
/// fails because of what a file holds.
std::string json_text(const nlohmann::ordered_json& j, int indent = 2);

} // namespace aam::host
