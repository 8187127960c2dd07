// Checks shared by the subcommands' parsers (see command.h).
#include "command.h"

#include <cmath>
#include <cstdlib>

namespace aam::cli {

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return "expected a finite number, got " + text;
        return {};
      },
      "FINITE");
}

} // namespace aam::cli
