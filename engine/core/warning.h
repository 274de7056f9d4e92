#pragma once
// Warnings from the libraries: something was repaired or skipped, and the work goes on. Libraries
// call warn(); where the text goes is the application's choice (the CLI prints
// "vkmarch: warning: MESSAGE" on stderr, which is also what happens when nobody chose).
#include <functional>
#include <string>

namespace vkm {

using WarningSink = std::function<void(const std::string& message)>;

// Replaces the sink (thread-safe; an empty sink restores the default) and returns the previous.
WarningSink setWarningSink(WarningSink sink);

// `message` names what it is about ("FILE: what"); safe to call from any thread.
void warn(const std::string& message);

}  // namespace vkm
