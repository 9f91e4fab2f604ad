// kinerr.allocate (python/kinerr/allocate.py): tolerance allocation from a configuration tree,
// read by the same parser and rules as `kinerr allocate` (include/kinerr/app/allocate.hpp).
#include <filesystem>
#include <string>

#include "common.hpp"
#include "kinerr/app/allocate.hpp"

namespace kinerr::python {

void bind_allocate(py::module_& m) {
  m.def(
      "_allocate_text",
      [](const std::string& text, const std::string& source, const std::string& directory,
         const std::optional<std::filesystem::path>& out) {
        const AllocateConfig config = parse_allocate_config(text, source, directory);
        AllocationResult result;
        {
          py::gil_scoped_release release;
          result = allocate(config);
          if (out) write_allocation_outputs(config, result, *out);
        }
        return to_python(allocation_report(config, result));
      },
      py::arg("text"), py::arg("source") = "<python>", py::arg("directory") = ".",
      py::arg("out") = py::none(),
      "Parses an allocation configuration (YAML or JSON text, docs/config.md 'allocate'), runs "
      "it and returns the report (the dict NAME-allocation.json holds); with `out`, writes the "
      "output set there too. Raises ConfigError / InvalidInput as `kinerr allocate`.");
}

}  // namespace kinerr::python
