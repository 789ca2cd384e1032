// vkvr: volume rendering with every approximation under control.
#include <iostream>

#include "cmd/commands.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace vkvr::cmd {
int gExitStatus = kExitOk;
}

int main(int argc, char** argv) {
  using namespace vkvr;
  CLI::App app{"vkvr: reference volume rendering of unstructured meshes (Williams & Uselton 1996)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vkvr ") + VKVR_VERSION);
  for (auto reg : {cmd::registerSpecCommand, cmd::registerInfoCommand, cmd::registerRenderCommand,
                   cmd::registerDevicesCommand, cmd::registerStudyCommand})
    if (reg) reg(app);
  installInterruptCleanup();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitInputError;
  } catch (const InputError& e) {
    std::cerr << "vkvr: error: " << e.what() << "\n";
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "vkvr: internal error: " << e.what() << "\n";
    return 3;
  }
  return cmd::gExitStatus;
}
