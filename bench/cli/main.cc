// SPDX-License-Identifier: MIT
#include "bench/cli/cli.h"

int main(int argc, char** argv) { return jb::RunCli(argc, argv); }
