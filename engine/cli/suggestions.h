#pragma once
// "Did you mean" for command lines: the nearest subcommand or flag to a misspelt one.
#include <CLI/CLI.hpp>

#include <string>

namespace vkm::cli {

// For a command line CLI11 refused: "did you mean 'render'?" for an unknown subcommand, "did you
// mean '--output'?" for an unknown flag of the subcommand given (or of vkmarch itself); "" when
// nothing is near enough to be a typo.
std::string suggestionFor(const CLI::App& app, int argc, const char* const* argv);

}  // namespace vkm::cli
