#pragma once
// The arm description: a planar serial chain of revolute joints and rigid links, and its
// compilation into a product of independent random SE(2) factors g_1 g_2 ... g_K (base first).
//
// A link i contributes a joint rotation R(theta0_i + e_i), e_i ~ its joint error model, followed
// by the rigid translation T(L_i) along the rotated x axis (paper eq. 7: the link frame sits at
// (L cos theta, L sin theta) with orientation theta). A fixed base pose precedes the first
// joint, a fixed tool offset follows the last link.
#include <complex>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "kinerr/core/provenance.hpp"

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/link_error_models.hpp"

namespace kinerr {

struct SE2Link {
  double length = 1.0;             ///< L >= 0, in the chain's length unit
  double nominal_angle = 0.0;      ///< theta0, radians, relative to the previous link
  AngleErrorModelPtr joint_error;  ///< density of e = theta - theta0; null: an exact joint
  /// Density of delta = L_actual - L; null: an exact length. The link is then T(L + delta).
  std::shared_ptr<const LengthErrorModel> length_error;
  /// Measured errors G of the link's end frame, applied after T(L + delta); null: none.
  std::shared_ptr<const FrameErrorSamples> end_frame_error;
};

struct SE2Chain {
  std::vector<SE2Link> links;  ///< base first
  SE2 base;                    ///< pose of the first joint in the world frame
  SE2 tool;                    ///< fixed offset of the tool frame after the last link
  std::string length_unit = "m";

  /// @throws InvalidInput naming links[i].length etc. for negative or non-finite values.
  void validate() const;
  /// Pose with every joint at its nominal angle.
  SE2 nominal_end_pose() const;
  /// Pose for given joint errors e_i (one per link; exact joints ignore theirs), with nominal
  /// lengths and no end-frame errors (link errors are drawn only through factorize()).
  SE2 end_pose(std::span<const double> joint_errors) const;
  /// Sum of link lengths (the workspace radius of the position density when base/tool are
  /// identities).
  double reach() const;
  Provenance describe() const;
};

/// The paper's example arm (section 4): n links of length 1, theta0 = 30 deg, wrapped-normal joints
/// in the paper's eq. 9 convention with parameter sigma2.
SE2Chain paper_chain(double sigma2, int link_count = 3);

struct WeightedPose {
  SE2 pose;
  double weight;
};

class SE2SpectrumPlan;

/// Moments of a factor's random element g = (t, theta), with t = x + i y written as a complex
/// number: what the exact position moments of a chain need (se2/resolution.hpp).
struct TranslationMoments {
  std::complex<double> mean;          ///< E t
  double abs2 = 0.0;                  ///< E |t|^2
  std::complex<double> square;        ///< E t^2
  std::complex<double> conj_rotated;  ///< E [conj(t) e^{i theta}]
  std::complex<double> rotated;       ///< E [t e^{i theta}]
  double max_radius = 0.0;            ///< largest |t| the factor takes
};

/// Mean and covariance of xi = log(nominal()^{-1} g) in exponential coordinates
/// (v_x, v_y, omega) of SE(2) (se2/gaussian.hpp): what the small-error Gaussian methods take
/// from a factor.
struct ExpCoordinateMoments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// One independent random SE(2) element of a chain, with everything the methods need: the Fourier
/// transform for the convolution method, draws for Monte Carlo, a weighted enumeration for brute
/// force. New kinds of link error derive from this.
class SE2Factor {
 public:
  virtual ~SE2Factor() = default;
  /// The element when there is no error.
  virtual SE2 nominal() const = 0;
  /// One draw.
  virtual SE2 sample(Rng& rng) const = 0;
  /// True if the factor has no randomness (sample() always equals nominal()).
  virtual bool deterministic() const = 0;
  /// `count` representative values with weights summing to 1 (one value if deterministic).
  virtual std::vector<WeightedPose> enumerate(int count) const = 0;
  /// Fourier matrix F(p_k) = int f(g) U(g^{-1}, p_k) dg (eq. 2) on |m|, |n| <= M, indexed
  /// [m + M, n + M], at the plan's node k.
  virtual void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t k,
                              Eigen::MatrixXcd& out) const = 0;
  /// rows(k, :) <- rows(k, :) F(p_k) for every node k at once: `rows` is (nodes x (2M+1)). This is
  /// the hot path of the position marginal, which needs only row m = 0 of the chain's spectrum.
  virtual void apply_right(const SE2SpectrumPlan& plan, Eigen::MatrixXcd& rows) const = 0;
  /// F(0) is diagonal with entries E[exp(i n theta)], the orientation's Fourier coefficients.
  virtual std::complex<double> orientation_coefficient(int n) const = 0;

  /// apply_right() for the nodes first_node .. first_node + rows.rows() - 1 only (row i of `rows`
  /// belongs to node first_node + i), so that blocks of nodes can be processed independently, in
  /// parallel. Must give every node the same values whatever the block. The default multiplies
  /// by fourier_matrix() node by node (O(M^2) per node, correct for any factor).
  virtual void apply_right_nodes(const SE2SpectrumPlan& plan, std::size_t first_node,
                                 Eigen::MatrixXcd& rows) const;
  /// product <- F(p_k) product, the step of the whole spectrum (SE2SpectrumPlan::full_spectrum).
  /// The default forms fourier_matrix() and multiplies (O(M^3)); a factor with a diagonal matrix
  /// scales the rows instead.
  virtual void apply_left(const SE2SpectrumPlan& plan, std::size_t k,
                          Eigen::MatrixXcd& product) const;
  /// Approximate real multiply-adds per node of apply_right_nodes(), for choosing between row
  /// products and matrix powers on runs of identical factors. Default: a dense product.
  virtual double row_cost(const SE2SpectrumPlan& plan) const;
  /// A string that fixes the factor's distribution completely (kind, nominal values, error model
  /// and parameters): factors with equal non-empty keys must have equal Fourier matrices. Used to
  /// find runs of identical links, whose spectra are then powers of one link matrix. Empty (the
  /// default): the factor equals only itself.
  virtual std::string identity_key() const { return {}; }
  /// Moments of g for the exact position moments. The default averages enumerate(1024).
  virtual TranslationMoments translation_moments() const;
  /// Exponential-coordinate mean and covariance about nominal(). The default averages the
  /// logarithms of enumerate(1024).
  virtual ExpCoordinateMoments exp_coordinate_moments() const;
};

using SE2FactorPtr = std::shared_ptr<const SE2Factor>;

}  // namespace kinerr
