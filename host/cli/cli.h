// The `aof` command line: parses arguments and calls the library. Returns the exit code:
// 0 success, 1 usage, 2 input, 3 device, 4 output (aof::ErrorKind).
#pragma once

namespace aof {
int runCli(int argc, char** argv);
}
