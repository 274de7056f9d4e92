#include "cli/suggestions.h"

#include <cctype>
#include <string_view>
#include <vector>

#include "core/text.h"

namespace vkm::cli {
namespace {

// Every spelling of the app's options: --long and -s.
void optionNames(const CLI::App& app, std::vector<std::string>& names) {
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
}

}  // namespace

std::string suggestionFor(const CLI::App& app, int argc, const char* const* argv) {
  std::vector<std::string> subcommands;
  const CLI::App* given = nullptr;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    subcommands.push_back(sub->get_name());
    if (argc > 1 && sub->get_name() == argv[1]) given = sub;
  }
  auto nearest = [](const std::string& word, const std::vector<std::string>& words) {
    std::vector<std::string_view> views(words.begin(), words.end());
    return nearestWord(word, views);
  };
  // An unknown subcommand: the first word, when it is no option.
  if (!given && argc > 1 && argv[1][0] != '-') {
    std::string near = nearest(argv[1], subcommands);
    return near.empty() ? "" : "did you mean '" + near + "'?";
  }
  std::vector<std::string> names;
  optionNames(app, names);
  if (given) optionNames(*given, names);
  for (int i = given ? 2 : 1; i < argc; ++i) {
    std::string word = argv[i];
    if (word.size() < 2 || word[0] != '-' || word == "--") continue;
    if (std::isdigit(static_cast<unsigned char>(word[1])) || word[1] == '.') continue;  // a negative number
    word = word.substr(0, word.find('='));
    bool known = false;
    for (const std::string& n : names) known = known || n == word;
    if (known) continue;
    std::string near = nearest(word, names);
    if (!near.empty()) return "did you mean '" + near + "'?";
  }
  return "";
}

}  // namespace vkm::cli
