// Subcommands of the vkvr CLI. Each *_cmd.cpp defines one register function,
// which adds its CLI11 subcommand and the callback that runs it. Callbacks
// throw vkvr::InputError for bad input; main turns that into exit status 2.
#pragma once

#include <CLI/CLI.hpp>

namespace vkvr::cmd {

// Each register function is declared weak so that the CLI builds while a
// subcommand's file is absent; main skips the ones not linked in.
#define VKVR_COMMAND(name) void name(CLI::App& app) __attribute__((weak))
VKVR_COMMAND(registerSpecCommand);     // vkvr spec check|resolve FILE
VKVR_COMMAND(registerInfoCommand);     // vkvr info MESH|IMAGE.exr
VKVR_COMMAND(registerRenderCommand);   // vkvr render SPEC -o OUT.exr --method exact|pt
VKVR_COMMAND(registerDevicesCommand);  // vkvr devices
VKVR_COMMAND(registerStudyCommand);    // vkvr study SPEC --sweep ...
#undef VKVR_COMMAND

// Set by a command's callback to the exit status it wants (default 0).
extern int gExitStatus;

}  // namespace vkvr::cmd
