#include "kinerr/app/resources.hpp"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "kinerr/app/config.hpp"
#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/resolution.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

namespace {

constexpr double kComplexBytes = 16.0, kDoubleBytes = 8.0;

std::string fixed3(double v) {
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

std::string count_text(double v) {
  if (v < 1e9 && v == std::floor(v)) return std::to_string(static_cast<long long>(std::llround(v)));
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

/// Largest Bessel order j <= cap with |J_j(x)| >= kNegligibleBessel somewhere below x: the bound
/// |J_j(x)| <= (x/2)^j / j! overestimates the translation bandwidth a little for large x.
int bandwidth_bound(double x, int cap) {
  if (!(x > 0.0)) return 0;
  const double log_half_x = std::log(x / 2.0), log_floor = std::log(kNegligibleBessel);
  double log_term = 0.0;  // log((x/2)^j / j!)
  for (int j = 1; j <= cap; ++j) {
    log_term += log_half_x - std::log(static_cast<double>(j));
    if (j > x && log_term < log_floor) return j - 1;
  }
  return cap;
}

struct GridInfo {
  std::string name;  // "cartesian", ...
  double values = 0.0;
  std::string shape;      // "160 x 160"
  double r_corner = 0.0;  // largest |(x, y)| of the grid (position grids)
  bool position = false;
};

std::vector<GridInfo> grid_infos(const RunConfig& c) {
  std::vector<GridInfo> grids;
  auto n = [](std::size_t v) { return static_cast<double>(v); };
  if (c.cartesian)
    grids.push_back(
        {"cartesian", n(c.cartesian->x_count) * n(c.cartesian->y_count),
         std::to_string(c.cartesian->x_count) + " x " + std::to_string(c.cartesian->y_count),
         corner_radius(c.cartesian->x_min, c.cartesian->x_max, c.cartesian->y_min,
                       c.cartesian->y_max),
         true});
  if (c.full)
    grids.push_back(
        {"full", n(c.full->plane.x_count) * n(c.full->plane.y_count) * n(c.full->theta_count),
         std::to_string(c.full->plane.x_count) + " x " + std::to_string(c.full->plane.y_count) +
             " x " + std::to_string(c.full->theta_count),
         corner_radius(c.full->plane.x_min, c.full->plane.x_max, c.full->plane.y_min,
                       c.full->plane.y_max),
         false});
  if (c.orientation)
    grids.push_back(
        {"orientation", n(c.orientation->count), std::to_string(c.orientation->count), 0.0, false});
  if (c.polar)
    grids.push_back({"polar", n(c.polar->r_count) * n(c.polar->phi_count),
                     std::to_string(c.polar->r_count) + " x " + std::to_string(c.polar->phi_count),
                     c.polar->r_max, true});
  return grids;
}

/// The factors' translation lengths and kinds, as the spectrum products see them.
struct FactorCosts {
  std::vector<double> row;   // multiply-adds per node for the position row
  std::vector<double> full;  // per node for the whole spectrum
};

/// Multiply-adds per node of one factor, as SE2Factor::row_cost() counts them (joint rotations
/// 2d, fixed transforms d (2 (2w + 1) + 12), anything else 4 d^2), without filling Bessel tables.
FactorCosts factor_costs(std::span<const SE2FactorPtr> factors, int band_limit, double p_max) {
  const double d = 2.0 * band_limit + 1.0;
  FactorCosts costs;
  for (const auto& f : factors) {
    const SE2 g = f->nominal();
    const double t = std::hypot(g.x(), g.y());
    if (t == 0.0) {
      costs.row.push_back(2.0 * d);
      costs.full.push_back(2.0 * d * d);
    } else if (f->deterministic()) {
      const double w = std::min(bandwidth_bound(p_max * t, 2 * band_limit), 2 * band_limit);
      costs.row.push_back(d * (2.0 * (2.0 * w + 1.0) + 12.0));
      costs.full.push_back(d * d * (2.0 * (2.0 * w + 1.0) + 12.0));
    } else {
      costs.row.push_back(4.0 * d * d);
      costs.full.push_back(4.0 * d * d * d);
    }
  }
  return costs;
}

/// Multiply-adds per node of the position row and of the whole spectrum: each run of identical
/// blocks either factor by factor or by repeated squaring, whichever is cheaper (as
/// SE2SpectrumPlan decides; 0.7 is its measured speed of matrix products against row products).
std::pair<double, double> spectrum_madds(std::span<const SE2FactorPtr> factors, int band_limit,
                                         double p_max) {
  const FactorCosts costs = factor_costs(factors, band_limit, p_max);
  const double d = 2.0 * band_limit + 1.0;
  double row = 0.0, full = 0.0;
  for (const FactorRun& run : find_factor_runs(factors)) {
    double row_block = 0.0, full_block = 0.0;
    for (std::size_t j = 0; j < run.period; ++j) {
      row_block += costs.row[run.begin + j];
      full_block += costs.full[run.begin + j];
    }
    const auto k = static_cast<unsigned long long>(run.repeats);
    const double products =
        static_cast<double>(run.period - 1) + static_cast<double>(std::bit_width(k) - 1);
    const double power = (4.0 * d * d * d * products + 4.0 * d * d * std::popcount(k)) / 0.7;
    row += std::min(row_block * static_cast<double>(run.repeats), power);
    full += run.repeats > 1
                ? std::min(full_block * static_cast<double>(run.repeats), power + full_block)
                : full_block;
  }
  return {row, full};
}

class Estimator {
 public:
  Estimator(const RunConfig& config, const Resolution* chosen, const CostConstants& k)
      : config_(config), chosen_(chosen), k_(k), grids_(grid_infos(config)) {
    estimate_.threads = resolve_threads(config.threads);  // the count the run itself will use
    speedup_ = 1.0 + k_.parallel_efficiency * (estimate_.threads - 1);
    factors_ = factorize(config.chain);
    // Monte Carlo draws wrapped-normal joints directly, every other random factor through its
    // model's sample().
    int normal = 0;
    for (const SE2Link& link : config.chain.links)
      normal += dynamic_cast<const WrappedNormal*>(link.joint_error.get()) ? 1 : 0;
    // fourier.frame: tool multiplies the error factors in the nominal tool frame.
    spectrum_factors_ = config.fourier && config.fourier_spec.frame == Frame::tool
                            ? tool_frame_model(config.chain).factors
                            : factors_;
    for (const auto& f : factors_) random_ += f->deterministic() ? 0 : 1;
    general_random_ = random_ - std::min(random_, normal);
  }

  RunEstimate run() {
    for (const GridInfo& g : grids_)  // make_grids(): the empty grids every method copies
      add("run", "grids." + g.name, g.shape + " values", g.values * kDoubleBytes, true, 0.0);
    if (config_.fourier) fourier();
    if (config_.exact) exact();
    if (config_.brute_force) brute_force();
    if (config_.monte_carlo) monte_carlo();
    for (const char* g : {"gaussian_first_order", "gaussian_second_order"})
      if (std::string(g) == "gaussian_first_order" ? config_.gaussian_first_order
                                                   : config_.gaussian_second_order)
        gaussian(g);
    // Writing outputs: a .npy is formatted in memory before it is written.
    double largest = 0.0;
    for (const GridInfo& g : grids_) largest = std::max(largest, g.values);
    add("outputs", "outputs.npy", "the largest density formatted as .npy",
        config_.outputs.npy ? largest * kDoubleBytes : 0.0, false, 0.0);

    std::map<std::string, double> own;
    double retained = 0.0;
    for (const CostTerm& t : estimate_.terms) {
      if (t.retained)
        retained += t.bytes;
      else
        own[t.method] += t.bytes;
      estimate_.seconds += t.seconds;
    }
    double largest_own = 0.0;
    for (const auto& [method, bytes] : own) largest_own = std::max(largest_own, bytes);
    estimate_.peak_bytes = retained + largest_own;
    return estimate_;
  }

 private:
  void add(std::string method, std::string field, std::string what, double bytes, bool retained,
           double seconds) {
    estimate_.terms.push_back(
        {std::move(method), std::move(field), std::move(what), bytes, retained, seconds});
  }
  double parallel(double one_core_seconds) const { return one_core_seconds / speedup_; }

  /// The result densities of one method: one copy of each grid it fills.
  void results(const std::string& method, bool with_full = true) {
    for (const GridInfo& g : grids_) {
      if (g.name == "full" && !with_full) continue;
      add(method, "grids." + g.name, g.shape + " values", g.values * kDoubleBytes, true, 0.0);
    }
  }

  void fourier() {
    const FourierSpec& spec = config_.fourier_spec;
    int band = spec.band_limit;
    double nodes = static_cast<double>(spec.quadrature.size());
    double p_max = spec.quadrature.size() ? spec.quadrature.pmax() : 0.0;
    std::string resolution_field = "fourier.p_grid";
    const bool accurate = spec.accuracy.accurate() && spec.frame != Frame::tool;
    if (spec.resolution_tolerance) {
      resolution_field = "fourier.resolution";
      if (chosen_) {
        band = chosen_->band_limit;
        nodes = static_cast<double>(chosen_->quadrature.size());
        p_max = chosen_->quadrature.pmax();
      } else {
        band = 64, nodes = 400, p_max = 200;
      }
    }
    const double reach = std::max(config_.chain.reach(), 1e-12);
    if (accurate) {
      // The hybrid p-rule of the accurate path: about p_max * 2 reach / (2 pi) trapezoid nodes
      // plus Gauss panels; error control doubles p_max from its start (typically 150-300 per
      // unit reach) until the estimate meets the tolerance.
      resolution_field = spec.accuracy.tolerance ? "fourier.tolerance" : "fourier.p_max";
      p_max = spec.accuracy.p_max ? *spec.accuracy.p_max : 2000.0 / reach;
      nodes = 1.5 * p_max * reach / std::numbers::pi + 200.0;
      band = spec.accuracy.tolerance ? std::max(band, 64) : band;
    }
    const double d = 2.0 * band + 1.0, m1 = band + 1.0;
    const std::string res_what =
        "M = " + std::to_string(band) + ", " + count_text(nodes) + " p nodes";
    const std::string band_field =
        spec.resolution_tolerance ? resolution_field : "fourier.band_limit";

    std::set<double> lengths;
    for (const auto& f : factors_) {
      const SE2 g = f->nominal();
      if (const double t = std::hypot(g.x(), g.y()); t > 0.0) lengths.insert(t);
    }
    const double tables = static_cast<double>(lengths.size());
    add("fourier", resolution_field,
        res_what + ", Bessel tables for " + count_text(tables) + " link lengths",
        tables * nodes * (6.0 * band + 2.0) * kDoubleBytes, false,
        tables * nodes * (2.0 * band + 1.0) * k_.bessel_value);
    const auto [row_madds, full_madds] = spectrum_madds(spectrum_factors_, band, p_max);
    const std::string links =
        count_text(static_cast<double>(config_.chain.links.size())) + " links";
    bool position = false;
    for (const GridInfo& g : grids_) position |= g.position;
    if (position || config_.queries) {
      add("fourier", band_field, "the spectrum row (" + res_what + ", " + links + ")",
          4.0 * nodes * d * kComplexBytes, false, parallel(nodes * row_madds * k_.row_madd));
    }
    if (config_.queries) queries(band, nodes, row_madds, p_max, reach);
    for (const GridInfo& g : grids_) {
      const std::string field = "grids." + g.name;
      if (g.name == "orientation") continue;  // d coefficients and one sum per point
      if (accurate && g.position) {
        add("fourier", resolution_field,
            g.shape + " points by the accurate path (" + res_what + ")",
            4.0 * nodes * m1 * kComplexBytes, false,
            g.values * k_.accurate_point + nodes * m1 * 200 * k_.synthesis_madd);
        continue;
      }
      if (g.name == "polar") {
        const double r = static_cast<double>(config_.polar->r_count),
                     phi = static_cast<double>(config_.polar->phi_count);
        add("fourier", field,
            g.shape + " polar points: a table of " + count_text(m1 * r * nodes) + " Bessel values",
            (m1 * r * nodes + d * phi) * kDoubleBytes, false,
            parallel(m1 * r * nodes * (k_.bessel_value + k_.synthesis_madd) +
                     d * phi * r * k_.synthesis_madd));
      } else if (g.name == "cartesian") {
        const double rows = std::ceil(std::max(g.r_corner, 1e-9) * 2.0 * p_max) + 19.0;
        add("fourier", field,
            g.shape + " points from a radial table of " + count_text(rows) + " x " + count_text(m1),
            (rows + nodes) * m1 * kComplexBytes, false,
            parallel(rows * nodes * m1 * (k_.bessel_value + k_.synthesis_madd) +
                     g.values * (16.0 * m1 * k_.synthesis_madd + k_.grid_point)));
      } else if (g.name == "full") {
        const double rows = std::ceil(std::max(g.r_corner, 1e-9) * 2.0 * p_max) + 19.0;
        const double theta = static_cast<double>(config_.full->theta_count);
        const double xy = g.values / theta;
        add("fourier", band_field,
            "the whole spectrum for grids.full (" + res_what + ": " + count_text(nodes * d * d) +
                " entries, " + links + ")",
            3.0 * nodes * d * d * kComplexBytes, false, parallel(nodes * full_madds * k_.row_madd));
        add("fourier", field,
            g.shape + " values from a radial table of " + count_text(rows) + " x " +
                count_text(d * d) + " columns",
            (rows + nodes) * d * d * kComplexBytes, false,
            parallel(rows * nodes * (d * d * k_.synthesis_madd + 2.0 * band * k_.bessel_value) +
                     xy * (17.0 * d * d * k_.synthesis_madd + k_.grid_point) +
                     g.values * d * k_.synthesis_madd));
      }
    }
    results("fourier");
  }

  /// answer_queries() (se2/queries.cpp): one spectrum row, read about each point asked for (the
  /// target; the mean, for the highest-density grid) through that point's shift column (a table
  /// of M + 1 Bessel orders and 2M + 1 multiply-adds per node); the disc series once per eps and
  /// about kRadiusEvaluations times per radius (a 64-step bracket and Newton), also for the
  /// 0.9999 extent and the grid's half-width, 2 Bessel values per node each; on the
  /// highest-density grid one radial table and 2 x 2 Gauss points per cell, then the cells'
  /// sort. Joint queries: one row per orientation frequency (j = 1..M in the base frame; in the
  /// tool frame until the terms fade, kToolFrequencies assumed, at most max_frequencies), each
  /// read through its shift column, all from one Bessel table of 2M + 1 orders.
  void queries(int band, double nodes, double row_madds, double p_max, double reach) {
    constexpr double kRadiusEvaluations = 80.0, kToolFrequencies = 512.0;
    const QuerySpec& q = *config_.queries;
    const double hdr = static_cast<double>(q.hdr_grid_count);
    const bool with_hdr = !q.hdr_probabilities.empty();
    const double m1 = band + 1.0, d = 2.0 * band + 1.0;
    const double row_seconds = parallel(nodes * row_madds * k_.row_madd);
    const double points = with_hdr ? 2.0 : 1.0;  // shift columns: the target, the mean
    const double column_seconds = nodes * (m1 * k_.bessel_value + d * k_.synthesis_madd);
    const double radii =
        static_cast<double>(q.radius_probabilities.size()) + (with_hdr ? 2.0 : 1.0);
    const double disc_seconds = (static_cast<double>(q.eps.size()) + kRadiusEvaluations * radii) *
                                2.0 * nodes * k_.bessel_value;
    const double table_rows = std::ceil(2.0 * reach * 2.0 * p_max) + 19.0;
    const double grid_seconds =
        with_hdr ? parallel(table_rows * nodes * m1 * (k_.bessel_value + k_.synthesis_madd) +
                            4.0 * hdr * hdr * (16.0 * m1 * k_.synthesis_madd + k_.grid_point)) +
                       hdr * hdr * k_.query_point
                 : 0.0;
    add("fourier_queries", "queries.hdr_grid",
        "one spectrum row, " + count_text(points) + " shift columns" +
            (with_hdr ? ", " + count_text(hdr) + " x " + count_text(hdr) + " highest-density cells"
                      : std::string()),
        nodes * (d + m1) * kComplexBytes +
            (with_hdr ? 3.0 * hdr * hdr * kDoubleBytes + (table_rows + nodes) * m1 * kComplexBytes
                      : 0.0),
        false, row_seconds + points * column_seconds + disc_seconds + grid_seconds);
    if (!q.delta.empty() && !q.eps.empty()) {
      const double frequencies =
          config_.fourier_spec.frame == Frame::tool
              ? std::min(kToolFrequencies, static_cast<double>(q.max_frequencies))
              : static_cast<double>(band);
      const double shift_table = nodes * d * k_.bessel_value;  // once, for every frequency
      const double joint_column = nodes * d * k_.synthesis_madd;
      const double joint_discs = static_cast<double>(q.eps.size()) * 2.0 * nodes * k_.bessel_value;
      add("fourier_queries", "queries.delta",
          "joint queries: " + count_text(frequencies) + " twisted spectrum rows (M = " +
              std::to_string(band) + ", " + count_text(nodes) + " p nodes)",
          2.0 * nodes * d * kComplexBytes + nodes * d * kDoubleBytes, false,
          shift_table + frequencies * (row_seconds + parallel(joint_column + joint_discs)));
    }
  }

  void exact() {
    for (const GridInfo& g : grids_) {
      const bool full = g.name == "full";
      if (full && random_ != 3) continue;  // the full exact density exists for 3R chains only
      add("exact", "grids." + g.name, g.shape + " exact points", 0.0, false,
          parallel(g.values * (full ? k_.exact_full_point : k_.exact_point)));
    }
    results("exact", random_ == 3);
  }

  double cells() const {
    double c = 0.0;
    for (const GridInfo& g : grids_) c += g.values;
    return c;
  }

  void brute_force() {
    const double k = config_.brute_force->samples_per_factor;
    const double poses = std::pow(k, static_cast<double>(random_));
    const double grids = static_cast<double>(grids_.size());
    add("brute_force", "methods.brute_force.samples_per_joint",
        count_text(k) + "^" + std::to_string(random_) + " = " + count_text(poses) + " poses",
        2.0 * cells() * kDoubleBytes + estimate_.threads * 16384.0 * (8.0 + 4.0 * grids) +
            k * random_ * 40.0,
        false, parallel(poses * k_.bf_pose) + poses * grids * k_.bf_bin);
    results("brute_force");
  }

  void monte_carlo() {
    const double samples = static_cast<double>(config_.monte_carlo->samples);
    const double grids = static_cast<double>(grids_.size());
    const double per_thread = (cells() + grids) * kDoubleBytes;
    const double blocks = std::ceil(samples / static_cast<double>(kMonteCarloBlockSize));
    const double threads = std::min(
        {static_cast<double>(estimate_.threads), blocks,
         std::max(1.0, std::floor(static_cast<double>(std::size_t{1} << 30) / per_thread))});
    const double factor_cost = random_ * k_.mc_factor + general_random_ * k_.mc_general_factor;
    const double per_sample =
        factor_cost + grids * k_.mc_sample + (config_.polar ? k_.mc_polar : 0.0);
    add("monte_carlo", "methods.monte_carlo.samples",
        count_text(samples) + " samples x " + std::to_string(random_) + " random factors",
        (threads + 1.0) * per_thread, false, parallel(samples * per_sample));
    results("monte_carlo");
    if (config_.queries && config_.fourier)
      add("monte_carlo_queries", "methods.monte_carlo.samples",
          count_text(samples) + " samples for the queries", 0.0, false,
          parallel(samples * (factor_cost + k_.mc_sample * 4.0 + answers() * k_.mc_query)));
  }

  /// Query answers the Monte Carlo check counts per sample.
  double answers() const {
    const QuerySpec& q = *config_.queries;
    return static_cast<double>(q.eps.size() * (1 + q.delta.size()) + q.radius_probabilities.size() +
                               q.hdr_probabilities.size());
  }

  void gaussian(const std::string& method) {
    for (const GridInfo& g : grids_)
      add(method, "grids." + g.name, g.shape + " Gaussian points", 0.0, false,
          parallel(g.values * k_.gaussian_point));
    results(method);
  }

  const RunConfig& config_;
  const Resolution* chosen_;
  CostConstants k_;
  std::vector<GridInfo> grids_;
  std::vector<SE2FactorPtr> factors_;
  std::vector<SE2FactorPtr> spectrum_factors_;
  int random_ = 0, general_random_ = 0;
  double speedup_ = 1.0;
  RunEstimate estimate_;
};

}  // namespace

double RunEstimate::method_seconds(const std::string& method) const {
  double s = 0.0;
  for (const CostTerm& t : terms)
    if (t.method == method) s += t.seconds;
  return s;
}

double RunEstimate::result_bytes() const {
  double b = 0.0;
  for (const CostTerm& t : terms)
    if (t.retained && t.method != "run") b += t.bytes;
  return b;
}

nlohmann::json RunEstimate::to_json() const {
  nlohmann::json j{{"threads", threads}, {"peak_bytes", peak_bytes}, {"seconds", seconds}};
  j["terms"] = nlohmann::json::array();
  for (const CostTerm& t : terms)
    j["terms"].push_back({{"method", t.method},
                          {"field", t.field},
                          {"what", t.what},
                          {"bytes", t.bytes},
                          {"retained", t.retained},
                          {"seconds", t.seconds}});
  return j;
}

RunEstimate estimate_run(const RunConfig& config, const Resolution* chosen,
                         const CostConstants& constants) {
  return Estimator(config, chosen, constants).run();
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) bytes /= 1000.0, ++u;
  return fixed3(bytes) + " " + units[u];
}

std::string format_seconds(double s) {
  if (s < 1.0) return fixed3(s) + " s";
  if (s < 10.0) {
    std::ostringstream out;
    out << std::fixed;
    out.precision(1);
    out << s << " s";
    return out.str();
  }
  if (s < 60.0) return std::to_string(static_cast<int>(std::lround(s))) + " s";
  if (s < 3600.0) return fixed3(s / 60.0) + " min";
  if (s < 86400.0 * 2) return fixed3(s / 3600.0) + " h";
  if (s < 86400.0 * 365 * 2) return fixed3(s / 86400.0) + " days";
  return fixed3(s / (86400.0 * 365.25)) + " years";
}

void check_resources(const RunEstimate& estimate, const RunConfig& config) {
  // Fixed caps first: they hold whatever the limits say.
  for (const GridInfo& g : grid_infos(config))
    if (g.values > static_cast<double>(kMaxGridValues))
      throw ResourceLimit("grids." + g.name + ": " + g.shape + " = " + count_text(g.values) +
                          " values exceed kinerr's limit of 2^28 (" +
                          std::to_string(kMaxGridValues) + ") values per grid");
  if (config.monte_carlo && config.monte_carlo->samples > kMaxMonteCarloSamples)
    throw ResourceLimit(
        "methods.monte_carlo.samples: " + std::to_string(config.monte_carlo->samples) +
        " samples exceed kinerr's limit of 2^40");
  if (config.brute_force) {
    int random = 0;
    for (const auto& f : factorize(config.chain)) random += f->deterministic() ? 0 : 1;
    const double poses =
        std::pow(static_cast<double>(config.brute_force->samples_per_factor), random);
    if (poses > static_cast<double>(kMaxBruteForcePoses))
      throw ResourceLimit("methods.brute_force.samples_per_joint: " +
                          std::to_string(config.brute_force->samples_per_factor) + "^" +
                          std::to_string(random) + " = " + count_text(poses) +
                          " poses exceed kinerr's limit of 2^36 (" +
                          count_text(static_cast<double>(kMaxBruteForcePoses)) + ")");
  }

  const ResourceLimits& limits = config.limits;
  const double max_bytes = limits.memory_bytes();
  if (estimate.peak_bytes > max_bytes) {
    // The field holding the most memory: retained terms of every method plus the own terms of
    // the method with the largest own use.
    std::map<std::string, double> own;
    for (const CostTerm& t : estimate.terms)
      if (!t.retained) own[t.method] += t.bytes;
    std::string heavy;
    double heavy_bytes = -1.0;
    for (const auto& [method, bytes] : own)
      if (bytes > heavy_bytes) heavy = method, heavy_bytes = bytes;
    std::map<std::string, double> by_field;
    std::map<std::string, const CostTerm*> largest;
    for (const CostTerm& t : estimate.terms)
      if (t.retained || t.method == heavy) {
        by_field[t.field] += t.bytes;
        if (!largest[t.field] || t.bytes > largest[t.field]->bytes) largest[t.field] = &t;
      }
    auto worst = std::max_element(by_field.begin(), by_field.end(),
                                  [](const auto& a, const auto& b) { return a.second < b.second; });
    std::string description = largest[worst->first]->what;
    int copies = 0;  // result densities and templates of one grid have the same description
    for (const CostTerm& t : estimate.terms)
      if ((t.retained || t.method == heavy) && t.field == worst->first && t.what == description &&
          t.bytes > 0.0)
        ++copies;
    description += copies > 1 ? " (" + std::to_string(copies) + " copies, ~" : " (~";
    throw ResourceLimit(worst->first + ": " + description + format_bytes(worst->second) +
                        ") make the run need ~" + format_bytes(estimate.peak_bytes) +
                        ", more than the limit " + format_bytes(max_bytes) +
                        (limits.max_memory_bytes > 0.0 ? "" : " (half the physical memory)") +
                        "; raise it with limits.max_memory_gb or --max-memory-gb");
  }
  if (estimate.seconds > limits.max_seconds) {
    const CostTerm* worst = nullptr;
    for (const CostTerm& t : estimate.terms)
      if (!worst || t.seconds > worst->seconds) worst = &t;
    throw ResourceLimit(
        worst->field + ": " + worst->what + " take ~" + format_seconds(worst->seconds) + " (" +
        worst->method + ", " + std::to_string(estimate.threads) + " threads) of the run's ~" +
        format_seconds(estimate.seconds) + ", more than the limit " +
        format_seconds(limits.max_seconds) + "; raise it with limits.max_seconds or --max-seconds");
  }
}

}  // namespace kinerr
