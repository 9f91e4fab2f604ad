// Sampling references: seeded Monte Carlo and the paper's brute-force enumeration, as histograms
// on the same grids the Fourier method uses.
#include "kinerr/se2/sampling.hpp"
#include "common.hpp"

namespace kinerr::python {

namespace {

/// Grid templates from a GridDensity or a sequence of them; `single` tells which it was.
std::vector<GridDensity> grid_templates(const py::object& grids, bool& single) {
  single = py::isinstance<GridDensity>(grids);
  if (single) return {grids.cast<GridDensity>()};
  try {
    return grids.cast<std::vector<GridDensity>>();
  } catch (const py::cast_error&) {
    throw py::type_error("grids: expected a GridDensity or a sequence of GridDensity");
  }
}

py::object grid_results(std::vector<GridDensity>&& grids, bool single) {
  if (single) return py::cast(std::move(grids.front()));
  return py::cast(std::move(grids));
}

}  // namespace

void bind_sampling(py::module_& m) {
  py::class_<MonteCarloOptions>(m, "MonteCarloOptions", "Monte Carlo settings of a run.")
      .def(py::init([](std::uint64_t samples, std::uint64_t seed, int threads) {
             return MonteCarloOptions{samples, seed, threads};
           }),
           py::arg("samples") = 1'000'000, py::arg("seed") = 1, py::arg("threads") = 0,
           "Number of samples, seed, threads (0: all hardware threads; the result does not "
           "depend on it).")
      .def_readwrite("samples", &MonteCarloOptions::samples, "Number of draws.")
      .def_readwrite("seed", &MonteCarloOptions::seed, "Seed of the random streams.")
      .def_readwrite("threads", &MonteCarloOptions::threads,
                     "Threads (0: all hardware threads); the result does not depend on it.")
      .def(
          "__repr__",
          [](const MonteCarloOptions& o) {
            return "MonteCarloOptions(samples=" + std::to_string(o.samples) +
                   ", seed=" + std::to_string(o.seed) + ", threads=" + std::to_string(o.threads) +
                   ")";
          },
          "MonteCarloOptions(samples=..., seed=..., threads=...).");
  py::class_<BruteForceOptions>(m, "BruteForceOptions", "Brute-force settings of a run.")
      .def(py::init([](int samples_per_factor, int threads) {
             return BruteForceOptions{samples_per_factor, threads};
           }),
           py::arg("samples_per_factor") = 60, py::arg("threads") = 0,
           "K quantile values per random factor (K^R poses for R random factors), threads (0: "
           "all hardware threads; the result does not depend on it).")
      .def_readwrite("samples_per_factor", &BruteForceOptions::samples_per_factor,
                     "K: equal-probability midpoint quantiles F^-1((i + 1/2)/K), weight 1/K each.")
      .def_readwrite("threads", &BruteForceOptions::threads,
                     "Threads (0: all hardware threads); the result does not depend on it.")
      .def(
          "__repr__",
          [](const BruteForceOptions& o) {
            return "BruteForceOptions(samples_per_factor=" + std::to_string(o.samples_per_factor) +
                   ", threads=" + std::to_string(o.threads) + ")";
          },
          "BruteForceOptions(samples_per_factor=..., threads=...).");

  m.def(
      "monte_carlo",
      [](const py::object& source, const py::object& grids, std::uint64_t samples,
         std::uint64_t seed, int threads) {
        bool single = false;
        std::vector<GridDensity> targets = grid_templates(grids, single);
        const MonteCarloOptions options{samples, seed, threads};
        if (py::isinstance<SE2Chain>(source)) {
          const SE2Chain chain = source.cast<SE2Chain>();
          py::gil_scoped_release release;
          monte_carlo(chain, targets, options);
        } else {
          const auto factors = factors_of(source);
          py::gil_scoped_release release;
          monte_carlo(factors, targets, options);
        }
        return grid_results(std::move(targets), single);
      },
      py::arg("source"), py::arg("grids"), py::arg("samples") = 1'000'000, py::arg("seed") = 1,
      py::arg("threads") = 0,
      "Seeded Monte Carlo histograms (cell averages) of the end pose on `grids` (a GridDensity "
      "or a sequence; the templates are not modified, filled copies are returned in the same "
      "form). `source` is an SE2Chain (the path `execute_run` takes: joint errors drawn directly "
      "when the chain allows) or a sequence of SE2Factor; both draw the same numbers, so the "
      "histograms agree up to poses within rounding of a cell edge. Draws are made in blocks with "
      "one "
      "random stream each, so the result does not depend on `threads` (0: all hardware "
      "threads). Raises InvalidInput for samples == 0 or unsuitable grids, ResourceLimit past "
      "the library's limits.");

  m.def(
      "brute_force",
      [](const py::object& source, const py::object& grids, int samples_per_factor, int threads) {
        bool single = false;
        std::vector<GridDensity> targets = grid_templates(grids, single);
        const auto factors = factors_of(source);
        {
          py::gil_scoped_release release;
          brute_force(factors, targets, BruteForceOptions{samples_per_factor, threads});
        }
        return grid_results(std::move(targets), single);
      },
      py::arg("source"), py::arg("grids"), py::arg("samples_per_factor") = 60,
      py::arg("threads") = 0,
      "The paper's brute force (section 4): every combination of K = samples_per_factor "
      "equal-probability quantile values per random factor, binned like monte_carlo() (filled "
      "copies of `grids` are returned). `source`: an SE2Chain or a sequence of SE2Factor. The "
      "result does not depend on `threads`. Raises InvalidInput for samples_per_factor < 1, "
      "ResourceLimit past the pose limit.");
}

}  // namespace kinerr::python
