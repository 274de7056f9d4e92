#pragma once
#include <span>
#include <string>
#include <string_view>

namespace vkm {

// Edit distance, for "did you mean" suggestions.
size_t editDistance(std::string_view a, std::string_view b);

// The candidate nearest to `word`, or "" when none is plausibly a typo of it.
std::string nearestWord(std::string_view word, std::span<const std::string_view> candidates);

// The tail of an "unknown ..." message: "; did you mean 'NEAREST'?", or "" when no candidate is
// near enough to be a typo. Every "did you mean" of a file's message is built here.
std::string didYouMean(std::string_view word, std::span<const std::string_view> candidates);

// A number as messages and metadata show it: up to 10 significant digits, no trailing zeros.
std::string formatNumber(double v);

// The path's extension in lower case, with its dot (".exr"), or "" for none.
std::string lowerExtension(std::string_view path);

// `text` safe to print as part of one line: control characters (newlines, tabs, escapes) become
// C escapes, so a name or key from a file can neither split a message nor forge another line.
std::string printable(std::string_view text);

}  // namespace vkm
