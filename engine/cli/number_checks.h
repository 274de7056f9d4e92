#pragma once
// Checks of numeric command-line values, with messages a user can read: CLI11's own number
// validators let `nan` through (every comparison with it is false) and print their limits with
// 309 digits.
#include <CLI/CLI.hpp>

#include <string>

namespace vkm::cli {

// A finite number in [min, max] (either bound open when `open` says so).
CLI::Validator finiteRange(double min, double max);
// A finite number greater than 0.
CLI::Validator positiveNumber();
// A finite number, 0 or more.
CLI::Validator nonNegativeNumber();

// After parsing: every floating-point option of `app` and its parsed subcommands holds a finite
// number (the backstop for options without a check). Throws CLI::ValidationError.
void checkFiniteOptions(const CLI::App& app);

// A parse error as one line of text (CLI11's are two: the reason, then a hint).
std::string oneLine(const CLI::ParseError& e);

}  // namespace vkm::cli
