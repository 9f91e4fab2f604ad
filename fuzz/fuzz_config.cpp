// libFuzzer target: the `kinerr run` configuration loader, kinerr::parse_run_config.
//
// Every input must either parse or be refused with one of the documented exceptions
// (ConfigError, InvalidInput, ResourceLimit); any other exception (it escapes and aborts), a
// crash, a sanitizer report, a timeout or an out-of-memory is a finding.
#include <cstdint>
#include <string>

#include "loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string source = kinerr::fuzz::config_source(KINERR_SOURCE_DIR);
  try {
    kinerr::fuzz::load_config(std::string(reinterpret_cast<const char*>(data), size), source);
  } catch (const kinerr::ConfigError&) {
  } catch (const kinerr::InvalidInput&) {
  } catch (const kinerr::ResourceLimit&) {
  }
  return 0;
}
