#include "cli/number_checks.h"

#include <cmath>
#include <cstdlib>
#include <optional>

#include "scene/json_reader.h"

namespace vkm::cli {
namespace {

// The value as a number when all of it is one.
std::optional<double> parseNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

CLI::Validator numberCheck(std::string name, std::string want, bool (*ok)(double, double, double), double a, double b) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::optional<double> v = parseNumber(text);
        if (!v) return "expected a number, got '" + text + "'";
        if (!std::isfinite(*v) || !ok(*v, a, b)) return "must be " + want + ", got " + text;
        return {};
      },
      name);
}

}  // namespace

CLI::Validator finiteRange(double min, double max) {
  return numberCheck("[" + formatNumber(min) + " - " + formatNumber(max) + "]",
                     "a number from " + formatNumber(min) + " to " + formatNumber(max),
                     [](double v, double lo, double hi) { return v >= lo && v <= hi; }, min, max);
}

CLI::Validator positiveNumber() {
  return numberCheck("POSITIVE", "a finite number greater than 0", [](double v, double, double) { return v > 0; }, 0, 0);
}

CLI::Validator nonNegativeNumber() {
  return numberCheck("NONNEGATIVE", "a finite number, 0 or more", [](double v, double, double) { return v >= 0; }, 0, 0);
}

void checkFiniteOptions(const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0 || opt->get_type_name().rfind("FLOAT", 0) != 0) continue;
    for (const std::string& text : opt->results()) {
      std::optional<double> v = parseNumber(text);
      if (v && !std::isfinite(*v)) throw CLI::ValidationError(opt->get_name(), "must be a finite number, got " + text);
    }
  }
  for (const CLI::App* sub : app.get_subcommands()) checkFiniteOptions(*sub);
}

std::string oneLine(const CLI::ParseError& e) {
  std::string s = e.what();
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace vkm::cli
