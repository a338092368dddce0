// wmr-latency: DDS round-trip latency between two processes over the shipped profiles, with the
// raw UDP and bare Fast DDS baselines (latency/README.md). main() parses and dispatches
// (command_line.cpp); the matrix runner re-executes this binary as the ping, echo, udp-ping and
// udp-echo sides.

#include <CLI/CLI.hpp>

#include "command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "wmr-latency: DDS round-trip latency between two processes (ping and echo) over the "
      "project's loopback-only profiles, with raw UDP and bare Fast DDS baselines.\n"
      "Without a subcommand it runs the matrix of the options below (lists are comma-separated) "
      "and prints a table; the subcommands are the two sides, which it starts itself."};
  wmr::latency::CommandLine cl;
  wmr::latency::AddOptions(app, cl);
  CLI11_PARSE(app, argc, argv);
  return wmr::latency::RunCommandLine(cl);
}
