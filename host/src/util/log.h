// Minimal process-wide diagnostics: warnings and progress go to stderr, so stdout stays
// clean for results (CSV, JSON).
#pragma once

#include <string>

namespace aof {

void setQuiet(bool quiet);
bool isQuiet();
void logWarning(const std::string& message);
void logInfo(const std::string& message);

}  // namespace aof
