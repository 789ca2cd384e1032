// The harness library's version string (reported in its JSON output).
namespace vkvr::harness {
const char* version() { return "0.1.0"; }
}  // namespace vkvr::harness
