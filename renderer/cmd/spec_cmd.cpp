// vkvr spec check|resolve FILE: validate a generation spec, or print it fully
// resolved (every default explicit, paths absolute), as the paper asks that
// hard-wired parameters be stated too.
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cmd/commands.h"
#include "spec/spec.h"

namespace vkvr::cmd {

void registerSpecCommand(CLI::App& app) {
  auto* spec = app.add_subcommand("spec", "Check or resolve a generation spec (specs/README.md)");
  spec->require_subcommand(1);

  auto file = std::make_shared<std::string>();
  auto* check = spec->add_subcommand("check", "Validate FILE; print \"ok\" or the error (exit 2)");
  check->add_option("FILE", *file, "generation spec (JSON)")->required();
  check->callback([file] {
    loadSpec(*file);
    std::cout << "ok\n";
  });

  auto* resolve = spec->add_subcommand("resolve", "Print FILE fully resolved: every default explicit, paths absolute");
  resolve->add_option("FILE", *file, "generation spec (JSON)")->required();
  resolve->callback([file] { std::cout << toJson(loadSpec(*file)).dump(2) << "\n"; });
}

}  // namespace vkvr::cmd
