// The subcommands of surfcast. Each registers its options on a CLI11 subcommand and runs
// when chosen; run() returns the exit code or throws UserError.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>

namespace sc::app {

class Command {
public:
  virtual ~Command() = default;
  virtual int run() = 0;
  bool chosen() const { return m_sub && m_sub->parsed(); }

protected:
  CLI::App* m_sub = nullptr;
};

std::unique_ptr<Command> makeRenderCommand(CLI::App& parent);
std::unique_ptr<Command> makeBenchCommand(CLI::App& parent);
std::unique_ptr<Command> makeListCommand(CLI::App& parent);
std::unique_ptr<Command> makeExportCommand(CLI::App& parent);
std::unique_ptr<Command> makeDiffCommand(CLI::App& parent);
std::unique_ptr<Command> makeViewCommand(CLI::App& parent);
std::unique_ptr<Command> makeSurfCommand(CLI::App& parent);
std::unique_ptr<Command> makeSingularCommand(CLI::App& parent);

// Parses argv and runs the chosen command; returns the process exit code.
int runCli(int argc, char** argv);

} // namespace sc::app
