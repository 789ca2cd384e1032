// Writing outputs so that nothing is half-written: data goes to a temporary
// name beside the target and is renamed over it only when complete. An
// interrupted or failed write leaves the previous file (or none) in place.
#pragma once

#include <filesystem>
#include <functional>

namespace vkvr {

// Calls write(tmpPath) and then renames tmpPath to target. If write throws,
// the temporary is removed and the exception propagates. The temporary lives
// in target's folder so that the rename is atomic on POSIX filesystems.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

// Throws InputError (before any expensive work) if target's folder does not
// exist or is not writable, so a long render never ends in an unwritable path.
void checkWritable(const std::filesystem::path& target);

// The temporary file currently being written, if any; a SIGINT handler
// removes it (see installInterruptCleanup).
void installInterruptCleanup();

}  // namespace vkvr
