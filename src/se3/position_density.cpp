#include "kinerr/se3/position_density.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <numeric>
#include <string>

#include "kinerr/core/errors.hpp"

namespace kinerr {

SE3PositionGrid SE3PositionGrid::centred(const Eigen::Vector3d& centre,
                                         const Eigen::Vector3d& half_width,
                                         std::array<std::size_t, 3> cells) {
  SE3PositionGrid g;
  g.cells = cells;
  g.lower = centre - half_width;
  for (int a = 0; a < 3; ++a)
    g.step[a] = 2.0 * half_width[a] / static_cast<double>(std::max<std::size_t>(cells[a], 1));
  return g;
}

void SE3PositionGrid::validate() const {
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (cells[static_cast<std::size_t>(a)] < 1)
      throw InvalidInput("position_density.cells", "must be >= 1 per axis");
    total *= static_cast<double>(cells[static_cast<std::size_t>(a)]);
    if (!std::isfinite(step[a]) || !(step[a] > 0.0) || !std::isfinite(lower[a]))
      throw InvalidInput("position_density.half_width", "must be finite and > 0 on every axis");
  }
  if (total > static_cast<double>(1u << 20))
    throw InvalidInput("position_density.cells", "at most 2^20 cells in all");
}

namespace {

void check_probabilities(const std::vector<double>& ps, const char* field) {
  for (double p : ps)
    if (!(p > 0.0 && p < 1.0))
      throw InvalidInput(std::string("position_density.") + field,
                         "probabilities must lie in (0, 1)");
}

/// The k-th smallest (k = ceil(p n) - 1) of v, reordering v.
double quantile(std::vector<float>& v, double p) {
  const auto n = static_cast<double>(v.size());
  const auto k = static_cast<std::size_t>(std::max(0.0, std::ceil(p * n) - 1.0));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Mean-free spread / sqrt(G) of G group estimates.
double group_se(const std::vector<double>& x) {
  const auto g = static_cast<double>(x.size());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / g;
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean) / (g - 1.0);
  return std::sqrt(var / g);
}

/// Projection of flat cell values (per grid.size()) onto the two axes other than `dropped`,
/// summed (probabilities, not densities).
std::vector<double> project_sum(const SE3PositionGrid& grid, const std::vector<double>& p,
                                int dropped) {
  const auto& c = grid.cells;
  const std::size_t a = dropped == 0 ? 1 : 0, b = dropped == 2 ? 1 : 2;
  std::vector<double> out(c[a] * c[b], 0.0);
  for (std::size_t i = 0; i < c[0]; ++i)
    for (std::size_t j = 0; j < c[1]; ++j)
      for (std::size_t k = 0; k < c[2]; ++k) {
        const std::size_t idx[3] = {i, j, k};
        out[idx[a] * c[b] + idx[b]] += p[(i * c[1] + j) * c[2] + k];
      }
  return out;
}

}  // namespace

std::vector<SE3DensityRegion> density_regions(const SE3PositionGrid& grid,
                                              const std::vector<double>& density,
                                              const std::vector<double>& probabilities) {
  check_probabilities(probabilities, "regions");
  std::vector<double> sorted = density;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const double vol = grid.cell_volume();
  std::vector<SE3DensityRegion> out;
  for (double p : probabilities) {
    double mass = 0.0;
    std::size_t k = 0;
    while (k < sorted.size() && mass + sorted[k] * vol < p) mass += sorted[k++] * vol;
    if (k == sorted.size() || !(sorted[k] > 0.0))
      throw InvalidInput("position_density.regions", "the box holds only " + std::to_string(mass) +
                                                         " of the probability, " + "less than " +
                                                         std::to_string(p) + ": widen half_width");
    SE3DensityRegion r;
    r.probability = p;
    r.level = sorted[k];
    r.volume = (static_cast<double>(k) + (p - mass) / (sorted[k] * vol)) * vol;
    out.push_back(r);
  }
  return out;
}

SE3PositionDensity position_density(const SE3Chain& chain,
                                    const SE3PositionDensityOptions& density_options,
                                    const SE3SamplingOptions& options) {
  const SE3PositionGrid& grid = density_options.grid;
  grid.validate();
  check_probabilities(density_options.radius_probabilities, "radii");
  check_probabilities(density_options.region_probabilities, "regions");
  if (!density_options.centre.allFinite())
    throw InvalidInput("position_density.centre", "must be finite");
  const bool qmc = options.points == SE3SamplingOptions::Points::sobol;
  if (qmc && options.replicates < 2) throw InvalidInput("replicates", "sobol needs at least 2");
  if (density_options.groups < 2) throw InvalidInput("position_density.groups", "must be >= 2");
  // Pseudo-random: at most one group per block (few samples give fewer groups).
  const std::size_t blocks = SE3SamplingPlan::block_count(options.samples);
  const std::size_t groups = qmc ? options.replicates : std::min(density_options.groups, blocks);
  const bool want_se = !density_options.radius_probabilities.empty() ||
                       !density_options.region_probabilities.empty();
  if (want_se && groups < 2)
    throw InvalidInput("samples", "radii and regions need at least " +
                                      std::to_string(2 * kSE3SampleBlock) + " samples");

  const SE3SamplingPlan plan(chain);
  const std::size_t cells = grid.size();
  // Per group: cell counts, the samples it holds, and (for radii) its distances.
  std::vector<std::vector<std::uint32_t>> counts(groups, std::vector<std::uint32_t>(cells, 0));
  std::vector<double> group_n(groups, 0.0);
  std::vector<std::mutex> locks(groups);
  const bool want_radii = !density_options.radius_probabilities.empty();
  std::vector<std::vector<float>> distances(groups);
  const auto& c = grid.cells;
  const Eigen::Vector3d& x0 = density_options.centre;

  const std::size_t passes = qmc ? options.replicates : 1;
  for (std::size_t pass = 0; pass < passes; ++pass) {
    SE3SamplingOptions o = options;
    o.replicate = pass;
    // Distances indexed by sample, so that each group's list is in sample order for any
    // thread count (nth_element then sees the same input).
    std::vector<float> dist(want_radii ? options.samples : 0);
    plan.sample(o, [&](const SE3PoseBlock& b) {
      const std::size_t g = qmc ? pass : (b.first / kSE3SampleBlock) % groups;
      std::array<std::int64_t, kSE3SampleBlock> index{};
      for (std::size_t i = 0; i < b.count; ++i) {
        const double p[3] = {b.t[0][i], b.t[1][i], b.t[2][i]};
        if (want_radii) {
          const double dx = p[0] - x0[0], dy = p[1] - x0[1], dz = p[2] - x0[2];
          dist[b.first + i] = static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz));
        }
        std::int64_t flat = 0;
        for (int a = 0; a < 3 && flat >= 0; ++a) {
          const double u = std::floor((p[a] - grid.lower[a]) / grid.step[a]);
          if (!(u >= 0.0 && u < static_cast<double>(c[static_cast<std::size_t>(a)])))
            flat = -1;
          else
            flat = flat * static_cast<std::int64_t>(c[static_cast<std::size_t>(a)]) +
                   static_cast<std::int64_t>(u);
        }
        index[i] = flat;
      }
      const std::lock_guard lock(locks[g]);  // integer counts: the order does not matter
      group_n[g] += static_cast<double>(b.count);
      for (std::size_t i = 0; i < b.count; ++i)
        if (index[i] >= 0) ++counts[g][static_cast<std::size_t>(index[i])];
    });
    if (want_radii) {
      if (qmc) {
        distances[pass] = std::move(dist);
      } else {
        for (std::size_t i = 0; i < dist.size(); ++i)
          distances[(i / kSE3SampleBlock) % groups].push_back(dist[i]);
      }
    }
  }

  SE3PositionDensity out;
  out.grid = grid;
  out.samples = options.samples * passes;
  const double n = static_cast<double>(out.samples), vol = grid.cell_volume();
  // Per-group cell probabilities (count / group size) and the pooled ones.
  std::vector<std::vector<double>> gp(groups, std::vector<double>(cells));
  std::vector<double> pooled(cells, 0.0);
  for (std::size_t g = 0; g < groups; ++g)
    for (std::size_t k = 0; k < cells; ++k) {
      gp[g][k] = static_cast<double>(counts[g][k]) / group_n[g];
      pooled[k] += static_cast<double>(counts[g][k]) / n;
    }
  out.mass_outside = std::max(0.0, 1.0 - std::accumulate(pooled.begin(), pooled.end(), 0.0));
  // Standard errors of probabilities: binomial (pseudo-random) or the replicate spread.
  auto se_of = [&](const std::vector<double>& p, const std::vector<std::vector<double>>& per) {
    std::vector<double> se(p.size());
    std::vector<double> x(groups);
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (qmc) {
        for (std::size_t g = 0; g < groups; ++g) x[g] = per[g][k];
        se[k] = group_se(x);
      } else {
        se[k] = std::sqrt(p[k] * (1.0 - p[k]) / n);
      }
    }
    return se;
  };
  out.density.resize(cells);
  out.standard_error = se_of(pooled, gp);
  for (std::size_t k = 0; k < cells; ++k) {
    out.density[k] = pooled[k] / vol;
    out.standard_error[k] /= vol;
  }
  for (int dropped = 2, slot = 0; dropped >= 0; --dropped, ++slot) {
    SE3PositionProjection& pr = out.projections[static_cast<std::size_t>(slot)];
    pr.axes = {dropped == 0 ? 1 : 0, dropped == 2 ? 1 : 2};
    const double area = vol / grid.step[dropped];
    const std::vector<double> p = project_sum(grid, pooled, dropped);
    std::vector<std::vector<double>> per;
    if (qmc)
      for (const auto& q : gp) per.push_back(project_sum(grid, q, dropped));
    pr.standard_error = se_of(p, per);
    pr.density.resize(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
      pr.density[k] = p[k] / area;
      pr.standard_error[k] /= area;
    }
  }

  if (want_radii) {
    std::vector<float> all;
    if (!qmc) {
      all.reserve(options.samples);
      for (const auto& d : distances) all.insert(all.end(), d.begin(), d.end());
    }
    for (double p : density_options.radius_probabilities) {
      std::vector<double> per;
      for (auto& d : distances) per.push_back(quantile(d, p));
      const double r =
          qmc ? std::accumulate(per.begin(), per.end(), 0.0) / static_cast<double>(groups)
              : quantile(all, p);
      out.radii.push_back({p, r, group_se(per)});
    }
  }
  if (!density_options.region_probabilities.empty()) {
    out.regions = density_regions(grid, out.density, density_options.region_probabilities);
    std::vector<std::vector<SE3DensityRegion>> per;
    for (auto& q : gp) {
      for (double& v : q) v /= vol;
      per.push_back(density_regions(grid, q, density_options.region_probabilities));
    }
    for (std::size_t r = 0; r < out.regions.size(); ++r) {
      std::vector<double> v(groups), l(groups);
      for (std::size_t g = 0; g < groups; ++g) v[g] = per[g][r].volume, l[g] = per[g][r].level;
      out.regions[r].volume_se = group_se(v);
      out.regions[r].level_se = group_se(l);
      out.regions[r].level_count = out.regions[r].level * vol * n;
      if (qmc) {  // Sobol': the replicates' mean is the estimate
        out.regions[r].volume = std::accumulate(v.begin(), v.end(), 0.0) / double(groups);
        out.regions[r].level = std::accumulate(l.begin(), l.end(), 0.0) / double(groups);
      }
    }
  }
  return out;
}

}  // namespace kinerr
