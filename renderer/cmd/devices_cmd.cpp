// vkvr devices: the Vulkan devices `vkvr render --device` can pick.
#include <iostream>

#include "cmd/commands.h"
#include "vk/context.h"

namespace vkvr::cmd {

void registerDevicesCommand(CLI::App& app) {
  auto* sub = app.add_subcommand("devices", "List Vulkan devices (for vkvr render --method pt --device)");
  sub->callback([] {
    for (const auto& d : gpu::listDevices())
      std::cout << d.index << ": " << d.name << "  [" << d.type << ", Vulkan " << d.api << ", " << d.driver << "]"
                << (d.usable ? "" : "  (unusable: needs Vulkan 1.2 and a graphics+compute queue)") << "\n";
  });
}

}  // namespace vkvr::cmd
