#include "cli.h"

int main(int argc, char** argv) { return aof::runCli(argc, argv); }
