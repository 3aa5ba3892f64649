// The bench tools' entry point: runs `run`, printing an aof::Error as one line prefixed with
// the tool's name on stderr and exiting 2 (a usage or input problem, not a crash).
#pragma once

#include <aof/error.h>

#include <cstdio>

inline int benchMain(const char* tool, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const aof::Error& error) {
    std::fprintf(stderr, "%s: %s\n", tool, error.what());
    return 2;
  }
}
