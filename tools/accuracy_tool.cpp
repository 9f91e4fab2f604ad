// kinerr_accuracy_tool: the measurements behind docs/accuracy.md (driven by
// scripts/accuracy_report.py). Each command computes one density of one of the paper's cases on
// a Cartesian grid, writes it as STEM.npy + STEM.json and prints one JSON line with what it did and
// how long it took (best of `repeats` runs, one thread unless told otherwise).
//
//   exact   case=C [grid] [sub=S] out=STEM          exact point values (S = 1) or S x S sub-cell
//                                                   midpoint averages
//   fourier case=C [grid] method=paper|gl|accurate [p_max=P band=M window=W singular=0|1
//           clamp=0|1 nonnegative=0|1 repeats=R] out=STEM
//   mc      case=C [grid] samples=N [seed=S threads=T] out=STEM
//   brute   case=C [grid] k=K out=STEM
//   control case=C tolerance=T                      error control: choice, estimate, true error
//   l1      case=C [p_max band window singular clamp] plane and r < 2.8 L1 to the exact density
//
// Cases: eq9-0.1, eq9-0.3 (the paper's eq. 9 convention), std-0.1, std-0.3 (standard wrapped
// normal of variance sigma2). grid: half=3.2 spacing=0.02 (cell centres over [-half, half]^2).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "kinerr/app/io.hpp"
#include "kinerr/app/provenance_json.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Args = std::map<std::string, std::string>;

std::string get(const Args& a, const std::string& key, const std::string& fallback = "") {
  const auto it = a.find(key);
  if (it != a.end()) return it->second;
  if (fallback.empty()) throw std::invalid_argument("missing argument " + key + "=...");
  return fallback;
}
double number(const Args& a, const std::string& key, double fallback) {
  return std::stod(get(a, key, std::to_string(fallback)));
}

struct Case {
  kinerr::SE2Chain chain;
  int band = 16;  ///< band limit whose omitted coefficients are below 1e-11
};

Case make_case(const std::string& name) {
  const bool eq9 = name.rfind("eq9-", 0) == 0;
  if (!eq9 && name.rfind("std-", 0) != 0) throw std::invalid_argument("unknown case " + name);
  const double sigma2 = std::stod(name.substr(4));
  Case c;
  if (eq9) {
    c.chain = kinerr::paper_chain(sigma2, 3);
    c.band = sigma2 < 0.2 ? 16 : 10;  // e^{-n^2 sigma2} < 1e-11 beyond
  } else {
    c.chain = kinerr::paper_chain(sigma2, 3);
    const auto model =
        std::make_shared<kinerr::WrappedNormal>(kinerr::WrappedNormal::standard(std::sqrt(sigma2)));
    for (auto& link : c.chain.links) link.joint_error = model;
    c.band = sigma2 < 0.2 ? 23 : 13;  // e^{-n^2 sigma2 / 2} < 1e-11 beyond
  }
  return c;
}

kinerr::GridDensity make_grid(const Args& a) {
  const double half = number(a, "half", 3.2), spacing = number(a, "spacing", 0.02);
  return kinerr::make_cartesian_grid(
      -half, half, static_cast<std::size_t>(std::lround(2 * half / spacing)), "m");
}

kinerr::AccuracyOptions accuracy_options(const Args& a, const Case& c) {
  kinerr::AccuracyOptions o;
  o.band_limit = static_cast<int>(number(a, "band", c.band));
  o.p_max = number(a, "p_max", 300.0);
  o.window = kinerr::RadialWindow::named(get(a, "window", "exponential"));
  o.boundary_correction = number(a, "singular", 1) != 0.0;
  o.fold_correction = o.boundary_correction;
  o.clamp_support = number(a, "clamp", 1) != 0.0;
  o.threads = 1;
  return o;
}

template <class F>
double best_time(int repeats, F&& f) {
  double best = 1e300;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    const auto start = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

nlohmann::json run(const std::string& command, const Args& a) {
  const Case c = make_case(get(a, "case"));
  nlohmann::json out{{"command", command}, {"case", get(a, "case")}};
  if (command == "exact") {
    const int sub = static_cast<int>(number(a, "sub", 1));
    kinerr::GridDensity grid = make_grid(a);
    const kinerr::SE2ExactDensity exact(c.chain);
    kinerr::GridDensity fine = grid;
    for (auto& axis : fine.axes) {
      axis.start -= axis.step * (sub - 1) / (2.0 * sub);
      axis.step /= sub;
      axis.count *= static_cast<std::size_t>(sub);
    }
    kinerr::GridDensity values;
    out["seconds"] = best_time(1, [&] { values = exact.on_grid(fine); });
    if (sub > 1) {
      kinerr::GridDensity cells = grid;
      const std::size_t ny = grid.axes[1].count, fy = fine.axes[1].count;
      for (std::size_t i = 0; i < grid.axes[0].count; ++i)
        for (std::size_t j = 0; j < ny; ++j) {
          double sum = 0.0;
          for (int u = 0; u < sub; ++u)
            for (int v = 0; v < sub; ++v) sum += values.values[(sub * i + u) * fy + sub * j + v];
          cells.values[i * ny + j] = sum / (sub * sub);
        }
      cells.method = "exact";
      cells.sampling = "cell averages (sub-cell midpoints)";
      values = cells;
    }
    kinerr::write_density(get(a, "out"), values, {{"sub", sub}});
  } else if (command == "fourier") {
    const std::string method = get(a, "method");
    const kinerr::GridDensity grid = make_grid(a);
    const int repeats = static_cast<int>(number(a, "repeats", 3));
    const auto factors = kinerr::factorize(c.chain);
    kinerr::GridDensity d;
    double r_max = 0.0;
    for (double x : {grid.axes[0].value(0), grid.axes[0].value(grid.axes[0].count - 1)})
      for (double y : {grid.axes[1].value(0), grid.axes[1].value(grid.axes[1].count - 1)})
        r_max = std::max(r_max, std::hypot(x, y));
    if (method == "paper" || method == "gl") {
      const int band = method == "paper" ? 10 : static_cast<int>(number(a, "band", c.band));
      const double p_max = number(a, "p_max", 60.0);
      kinerr::RadialQuadrature q =
          method == "paper"
              ? kinerr::RadialQuadrature::paper_uniform(0.2, 300)
              : kinerr::RadialQuadrature::gauss_legendre(
                    p_max, static_cast<int>(std::ceil(p_max * (3.0 + r_max) / 20.0)), 16);
      if (method == "gl")
        q = kinerr::apply_window(q, kinerr::RadialWindow::named(get(a, "window", "none")));
      out["seconds"] = best_time(repeats, [&] {
        kinerr::SE2SpectrumPlan plan(band, q);
        plan.set_threads(1);
        const kinerr::SE2PositionDensity density(plan, plan.position_row(factors), r_max);
        d = density.on_grid(grid);
      });
      out["band_limit"] = band;
      out["nodes"] = q.size();
    } else if (method == "accurate") {
      const kinerr::AccuracyOptions options = accuracy_options(a, c);
      std::unique_ptr<kinerr::SE2AccuratePosition> density;
      out["seconds"] = best_time(repeats, [&] {
        density = std::make_unique<kinerr::SE2AccuratePosition>(c.chain, options);
        d = density->on_grid(grid);
      });
      out["band_limit"] = options.band_limit;
      out["nodes"] = density->node_count();
      out["table_points"] = density->table_points();
      out["description"] = provenance_to_json(density->describe());
    } else {
      throw std::invalid_argument("method must be paper, gl or accurate");
    }
    if (number(a, "nonnegative", 0) != 0.0) d = kinerr::clip_and_renormalise(d);
    kinerr::write_density(get(a, "out"), d, {{"method", method}});
  } else if (command == "mc" || command == "brute") {
    kinerr::GridDensity grid = make_grid(a);
    std::vector<kinerr::GridDensity> grids{grid};
    const auto factors = kinerr::factorize(c.chain);
    if (command == "mc") {
      kinerr::MonteCarloOptions o;
      o.samples = static_cast<std::uint64_t>(number(a, "samples", 1e6));
      o.seed = static_cast<std::uint64_t>(number(a, "seed", 1));
      o.threads = static_cast<int>(number(a, "threads", 1));
      out["seconds"] = best_time(1, [&] { kinerr::monte_carlo(c.chain, grids, o); });
      out["samples"] = o.samples;
    } else {
      kinerr::BruteForceOptions o;
      o.samples_per_factor = static_cast<int>(number(a, "k", 60));
      o.threads = 1;
      out["seconds"] = best_time(1, [&] { kinerr::brute_force(factors, grids, o); });
      out["k"] = o.samples_per_factor;
    }
    kinerr::write_density(get(a, "out"), grids[0], {});
  } else if (command == "control") {
    const double tolerance = number(a, "tolerance", 1e-3);
    kinerr::ControlledPosition result;
    out["seconds"] =
        best_time(1, [&] { result = kinerr::controlled_position(c.chain, tolerance); });
    const kinerr::SE2ExactDensity exact(c.chain);
    auto reference = [&](double x, double y) { return exact.position(x, y); };
    const auto& res = result.resolution;
    out["tolerance"] = tolerance;
    out["p_max"] = res.options.p_max;
    out["band_limit"] = res.options.band_limit;
    out["estimate"] = res.error_estimate;
    out["reached"] = res.reached;
    out["true_l1"] = result.density->l1_distance_to(reference, 12, 0);
  } else if (command == "l1") {
    const kinerr::AccuracyOptions options = accuracy_options(a, c);
    const kinerr::SE2AccuratePosition density(c.chain, options);
    const kinerr::SE2ExactDensity exact(c.chain);
    auto reference = [&](double x, double y) { return exact.position(x, y); };
    out["l1_plane"] = density.l1_distance_to(reference, 12, 0);
    out["l1_inner"] = density.l1_distance_to(reference, 12, 0, 2.8);
    out["options"] = provenance_to_json(options.describe());
  } else {
    throw std::invalid_argument("unknown command " + command);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: kinerr_accuracy_tool exact|fourier|mc|brute|control|l1 key=value ...\n";
    return 2;
  }
  Args args;
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      std::cerr << "kinerr_accuracy_tool: arguments are key=value, got " << s << "\n";
      return 2;
    }
    args[s.substr(0, eq)] = s.substr(eq + 1);
  }
  try {
    std::cout << run(argv[1], args).dump() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "kinerr_accuracy_tool: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
