#pragma once

// wmr-latency's command line: every option of the matrix runner and of its subcommands (the
// ping, echo, relay, udp-ping and udp-echo sides the runner starts, and the budget and wakeup
// analyses), and the dispatch to the one that was parsed.

#include <string>

#include <CLI/CLI.hpp>

#include "options.hpp"
#include "orchestrator.hpp"
#include "subcommands.hpp"

namespace wmr::latency {

struct CommandLine {
  RunOptions run;  // without a subcommand: the matrix
  PeerOptions peer;
  BudgetOptions budget;
  WakeupOptions wakeup;
  std::string log_level{"info"};
  // The subcommands, owned by the CLI::App that AddOptions filled.
  CLI::App* ping{nullptr};
  CLI::App* echo{nullptr};
  CLI::App* relay{nullptr};
  CLI::App* udp_ping{nullptr};
  CLI::App* udp_echo{nullptr};
  CLI::App* budget_command{nullptr};
  CLI::App* wakeup_command{nullptr};
};

// Defines the options and subcommands of `app`, bound to the members of `cl`.
void AddOptions(CLI::App& app, CommandLine& cl);

// After `app` parsed: runs the parsed subcommand (or the matrix) and returns the exit code.
int RunCommandLine(CommandLine& cl);

}  // namespace wmr::latency
