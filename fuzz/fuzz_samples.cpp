// libFuzzer target: the CSV sample-file loader (kinerr::parse_csv) and what consumes its rows,
// the empirical joint-error model (a kernel density on the circle) and measured end-frame errors
// (loaders.hpp).
//
// Every input must either load or be refused with a documented exception (InvalidInput,
// ResourceLimit); any other exception (it escapes and aborts), a crash, a sanitizer report, a
// timeout or an out-of-memory is a finding.
#include <cstdint>
#include <string>

#include "loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    kinerr::fuzz::load_samples(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const kinerr::InvalidInput&) {
  } catch (const kinerr::ResourceLimit&) {
  }
  return 0;
}
