// vkmarch: classic-illumination ray marching on Vulkan compute.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/suggestions.h"
#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"

int main(int argc, char** argv) {
  vkm::removeTemporariesOnSignals();  // an interrupted render leaves no partial file
  CLI::App app{"vkmarch: classic-illumination ray marcher on Vulkan compute (lavapipe or a GPU)"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "vkmarch " VKMARCH_VERSION);
  vkm::cli::Command render = vkm::cli::addRenderCommand(app);
  vkm::cli::Command bench = vkm::cli::addBenchCommand(app);
  vkm::cli::Command devices = vkm::cli::addDevicesCommand(app);
  vkm::cli::Command batch = vkm::cli::addBatchCommand(app);
  vkm::cli::Command preview = vkm::cli::addPreviewCommand(app);
  vkm::cli::Command compare = vkm::cli::addCompareCommand(app);
  vkm::cli::Command trade = vkm::cli::addTradeCommand(app);
  try {
    app.parse(argc, argv);
    vkm::cli::checkFiniteOptions(app);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // As every vkmarch error: one line, exit status 1, with the nearest name to a misspelt one.
    std::string hint = vkm::cli::suggestionFor(app, argc, argv);
    std::fprintf(stderr, "vkmarch: error: %s (%s)\n", vkm::printable(vkm::cli::oneLine(e)).c_str(),
                 hint.empty() ? "see --help" : vkm::printable(hint).c_str());
    return static_cast<int>(vkm::ErrorKind::Input);
  }
  try {
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("devices")) return devices();
    if (app.got_subcommand("batch")) return batch();
    if (app.got_subcommand("preview")) return preview();
    if (app.got_subcommand("compare")) return compare();
    if (app.got_subcommand("trade")) return trade();
    if (app.got_subcommand("render")) return render();
    std::printf("%s", app.help().c_str());
    return 0;
  } catch (const vkm::Error& e) {
    // User text inside a message cannot split it; an internal error keeps its lines (compiler logs).
    std::string message = e.kind() == vkm::ErrorKind::Internal ? e.what() : vkm::printable(e.what());
    std::fprintf(stderr, "vkmarch: error: %s\n", message.c_str());
    return e.exitCode();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkmarch: internal error: %s\n", vkm::printable(e.what()).c_str());
    return static_cast<int>(vkm::ErrorKind::Internal);
  }
}
