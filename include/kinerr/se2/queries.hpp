#pragma once
// Tolerance queries answered from the SE(2) Fourier transform of the end pose, and the same
// questions answered by a seeded Monte Carlo run for checking (docs/conventions.md, "Queries").
//
// All position questions are about a target point x0 (default: the nominal tool point). With the
// factor list shifted so that x0 is the origin (a fixed translation T(-x0) in front), and
// rhohat(p) its spectrum, the closed forms are (mu_k the p-weights, which contain p):
//
//   P(|x - x0| < eps)             = sum_k mu_k Re rhohat_00(p_k) eps J_1(p_k eps) / p_k,
//   P(|x - x0| < eps, |theta - theta0| < delta)
//                                 = sum_j a_j Psi(omega_j),   Psi(omega) = E[e^{i omega theta}
//                                 1_disc] = sum_k mu_k rhohat^omega_00(p_k) eps J_1(p_k eps) / p_k,
//     with the window's Fourier coefficients a_j = e^{-i omega_j theta0} 2 sin(omega_j delta) /
//     (omega_j P), omega_j = 2 pi j / P, on a period P >= (bound on |theta|) + |theta0| + delta
//     (so that no alias of the window meets the support); P = 2 pi and integer omega_j in the base
//     frame, where rhohat^m_00 = rhohat_mm;
//   the moments E[z] = lim 2i rhohat_01(p)/p, E|z|^2 = lim 4 (1 - rhohat_00(p))/p^2,
//     E[z^2] = lim -8 rhohat_02(p)/p^2 (z = x + i y about the frame's origin, unshifted product),
//     by Richardson extrapolation from two small p.
//
// Radii holding a probability invert the first formula; highest-density regions come from the
// position density on a grid around the mean (cell masses by a 2 x 2 Gauss rule).
#include <complex>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "kinerr/core/provenance.hpp"

#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

/// A factor list whose product is the end pose expressed in `frame`: world pose = frame * product.
/// Base frame: frame = identity and factorize(chain). Tool frame: frame = g_nom and the
/// conjugated error factors of factorize_tool_frame() (all TwistableFactor).
struct PoseModel {
  SE2 frame;
  std::vector<SE2FactorPtr> factors;
  bool tool_frame = false;
  /// A bound on |position in `frame`| (support of the position density about the frame origin).
  double support_radius = 0.0;
};

/// The base-frame and tool-frame models of a chain (support radii from the link lengths, length
/// tolerances and measured frames).
PoseModel base_frame_model(const SE2Chain& chain);
PoseModel tool_frame_model(const SE2Chain& chain);

struct QuerySpec {
  SE2 target;                 ///< x0 = (x, y) and theta0, world frame, radians
  std::vector<double> eps;    ///< disc radii (length unit), > 0
  std::vector<double> delta;  ///< orientation half-widths (rad), > 0: joint queries eps x delta
  std::vector<double> radius_probabilities{0.5, 0.9, 0.95, 0.99};
  std::vector<double> hdr_probabilities{0.5, 0.9, 0.99};
  bool moments = true;
  std::size_t hdr_grid_count = 201;  ///< points per axis of the HDR grid
  /// Stop the frequency sum of a joint query once 8 consecutive terms are below this in modulus
  /// (the terms fall like 1/j^3 for kinked orientation densities and usually alternate).
  double joint_tolerance = 1e-6;
  int max_frequencies = 4096;

  /// @throws InvalidInput ("queries.eps", "queries.delta", "queries.radii", "queries.hdr") for
  /// values that are not finite and > 0, probabilities outside (0, 1), grid counts < 8.
  void validate() const;
};

struct DiscAnswer {
  double eps = 0.0, probability = 0.0;
};
struct JointAnswer {
  double eps = 0.0, delta = 0.0, probability = 0.0;
  double period = 0.0;  ///< P of the window's Fourier series (rad)
  int frequencies = 0;  ///< omega_0 .. omega_J used
  /// J/2 times the largest of the last 8 terms: a bound on the neglected tail for terms that
  /// fall like 1/j^3 without alternating (alternating tails are far smaller).
  double truncation = 0.0;
};
struct RadiusAnswer {
  double probability = 0.0, radius = 0.0;
};
struct HdrAnswer {
  double probability = 0.0;  ///< requested
  double level = 0.0;        ///< density threshold (1 / length unit^2)
  double area = 0.0;         ///< area of the region (length unit^2)
  double mass = 0.0;         ///< Fourier mass of the cells above the level (~ probability)
  std::size_t cells = 0;
};
struct MomentAnswer {
  double radius = 0.0;  ///< the support radius about the model's frame origin
  double mass = 1.0;    ///< the moments are of the whole distribution
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();        ///< world frame
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< world frame
  /// E[e^{i (theta - theta0)}] (whole distribution, exact): circular mean theta0 + arg, circular
  /// standard deviation sqrt(-2 ln |.|).
  std::complex<double> orientation{1.0, 0.0};
};

struct QueryAnswers {
  std::vector<DiscAnswer> disc;
  std::vector<JointAnswer> joint;
  std::vector<RadiusAnswer> radii;
  std::vector<HdrAnswer> hdr;
  MomentAnswer moments;
  /// Position density on the HDR grid: cartesian_xy in the model's frame, coordinates relative
  /// to `hdr_origin`; values are cell averages (2 x 2 Gauss).
  GridDensity hdr_grid;
  Eigen::Vector2d hdr_origin = Eigen::Vector2d::Zero();
  SE2 frame;  ///< the model's frame
  Eigen::Vector2d target_local = Eigen::Vector2d::Zero();
  double seconds = 0.0;
  /// Resolution problems noticed (p-grid too coarse for the distances involved).
  std::vector<std::string> warnings;
};

/// Every query of `spec` from the Fourier transform on `plan`.
/// @throws InvalidInput as QuerySpec::validate(), or if a tool-frame model holds a random factor
/// that is not twistable.
QueryAnswers answer_queries(const SE2SpectrumPlan& plan, const PoseModel& model,
                            const QuerySpec& spec);

/// Disc probabilities P(|x - x0| < eps) for many eps from one shifted row (x0 in world frame).
std::vector<double> disc_probabilities(const SE2SpectrumPlan& plan, const PoseModel& model,
                                       const Eigen::Vector2d& target, std::span<const double> eps);

/// The model's Fourier densities on world grids (cartesian_xy, polar_rphi: point values of
/// p(x) = p_frame(frame^{-1} x); orientation: for a tool-frame model the series of the real angle
/// theta - theta_nom on a period just above its support, with the twisted orientation
/// coefficients, up to `max_terms` terms or until 8 in a row fall below 1e-8 in modulus).
/// @throws InvalidInput for a cartesian_xytheta grid with a tool-frame model.
void model_densities(const SE2SpectrumPlan& plan, const PoseModel& model,
                     const std::map<std::string, GridDensity>& grids,
                     std::map<std::string, GridDensity>& out, int max_terms = 1 << 16);

/// The nominal arm as a polyline: the base, every joint and the tool point (world frame).
std::vector<std::pair<double, double>> nominal_arm(const SE2Chain& chain);

/// A Monte Carlo estimate with its standard error.
struct Estimate {
  double value = 0.0, standard_error = 0.0;
};

struct QueryMonteCarlo {
  std::vector<Estimate> disc;              ///< per spec.eps
  std::vector<Estimate> joint;             ///< per (eps, delta), eps major
  std::vector<Estimate> radii;             ///< P(|x - x0| < Fourier radius), per probability
  std::vector<Estimate> hdr;               ///< mass of the Fourier HDR cells, per probability
  std::vector<Estimate> hdr_fourier_mass;  ///< (not random: the Fourier mass of those cells)
  Estimate mean_x, mean_y, cov_xx, cov_xy, cov_yy;      ///< world frame, all draws
  Estimate orientation_one_minus_cos, orientation_sin;  ///< E[1 - cos(theta - theta0)], E[sin]
  std::uint64_t samples = 0, seed = 0;
  double seconds = 0.0;
};

/// The queries' Monte Carlo counterparts, drawn from `factors` (base frame: their product is the
/// world pose): probabilities with binomial standard errors, moments with batch-means standard
/// errors over the fixed blocks of kMonteCarloBlockSize draws (block b from Rng::stream(seed, b),
/// blocks combined in order: the result does not depend on the thread count). Radii, HDR cells
/// and the moment radius are those of `answers`.
/// @throws InvalidInput for samples == 0.
QueryMonteCarlo monte_carlo_queries(std::span<const SE2FactorPtr> factors, const QuerySpec& spec,
                                    const QueryAnswers& answers, const MonteCarloOptions& options);

/// Units for reports: lengths carry `length`, angles are converted to `angle` (deg or rad).
struct ReportUnits {
  std::string length = "m";
  std::string angle = "deg";
  double rad_to_angle() const;
};

/// The answers (and, if given, the Monte Carlo estimates with z = (Fourier - MC) / SE) as JSON.
Provenance describe_queries(const QuerySpec& spec, const QueryAnswers& answers,
                            const QueryMonteCarlo* mc, const ReportUnits& units);
/// A short table of the same.
std::string format_queries(const QuerySpec& spec, const QueryAnswers& answers,
                           const QueryMonteCarlo* mc, const ReportUnits& units);

/// Every (Fourier, Monte Carlo) pair that describe_queries compares, with its z-score.
struct QueryComparison {
  std::string name;
  double fourier = 0.0, monte_carlo = 0.0, standard_error = 0.0, z = 0.0;
};
/// The family-wise two-sided limit on |z| for `count` comparisons at overall false-alarm rate
/// `alpha` (Sidak: each at 1 - (1 - alpha)^(1/count)), z = Phi^{-1}(1 - a/2); e.g. 3.29 for one
/// comparison, 4.05 for 15 at alpha = 1e-3 (docs/conventions.md, "Cross-checks").
/// @throws InvalidInput for count 0 or alpha outside (0, 1).
double family_wise_z_limit(std::size_t count, double alpha);

std::vector<QueryComparison> compare_queries(const QuerySpec& spec, const QueryAnswers& answers,
                                             const QueryMonteCarlo& mc);

}  // namespace kinerr
