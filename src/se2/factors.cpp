#include "kinerr/se2/factors.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <ios>
#include <mutex>
#include <numbers>
#include <sstream>

#include "core/simd_kernels.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/lie.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;

/// Exact text of doubles (hexfloat), for identity keys.
std::string exact_text(std::initializer_list<double> values) {
  std::ostringstream out;
  out << std::hexfloat;
  for (double v : values) out << v << ';';
  return out.str();
}

/// f(n) for n = -M..M (index n + M), computed once per band limit M and then shared by every
/// thread (the first call for a band limit fills it under the lock).
class BandTable {
 public:
  template <class Make>
  std::shared_ptr<const std::vector<cd>> get(int band, Make&& make) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!values_ || band_ != band) {
      auto values = std::make_shared<std::vector<cd>>(static_cast<std::size_t>(2 * band + 1));
      for (int n = -band; n <= band; ++n) (*values)[static_cast<std::size_t>(n + band)] = make(n);
      values_ = std::move(values);
      band_ = band;
    }
    return values_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const std::vector<cd>> values_;
  mutable int band_ = -1;
};

/// R(theta0 + e), e ~ model. F(p) = diag(exp(i n theta0) c_n), independent of p.
class JointRotation final : public SE2Factor {
 public:
  JointRotation(double nominal_angle, AngleErrorModelPtr model)
      : nominal_angle_(nominal_angle), model_(std::move(model)) {}

  SE2 nominal() const override { return SE2::rotation(nominal_angle_); }
  SE2 sample(Rng& rng) const override {
    return SE2::rotation(nominal_angle_ + (model_ ? model_->sample(rng) : 0.0));
  }
  bool deterministic() const override { return !model_; }
  std::vector<WeightedPose> enumerate(int count) const override {
    if (!model_) return {{nominal(), 1.0}};
    std::vector<WeightedPose> values;
    values.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      const double u = (i + 0.5) / count;
      values.push_back({SE2::rotation(nominal_angle_ + model_->quantile(u)), 1.0 / count});
    }
    return values;
  }
  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t,
                      Eigen::MatrixXcd& out) const override {
    const int m = plan.band_limit();
    out.setZero(plan.dimension(), plan.dimension());
    for (int n = -m; n <= m; ++n) out(n + m, n + m) = orientation_coefficient(n);
  }
  void apply_right(const SE2SpectrumPlan& plan, Eigen::MatrixXcd& rows) const override {
    apply_right_nodes(plan, 0, rows);
  }
  void apply_right_nodes(const SE2SpectrumPlan& plan, std::size_t,
                         Eigen::MatrixXcd& rows) const override {
    const int m = plan.band_limit();
    const auto c = coefficients(m);
    const auto nodes = static_cast<std::size_t>(rows.rows());
    for (int n = -m; n <= m; ++n) {
      const cd f = (*c)[static_cast<std::size_t>(n + m)];
      detail::scale_complex(reinterpret_cast<double*>(rows.col(n + m).data()), nodes, f.real(),
                            f.imag());
    }
  }
  void apply_left(const SE2SpectrumPlan& plan, std::size_t,
                  Eigen::MatrixXcd& product) const override {
    // F is diagonal: row n of the product is scaled by F_nn.
    const int m = plan.band_limit();
    const auto c = coefficients(m);
    for (int n = -m; n <= m; ++n) product.row(n + m) *= (*c)[static_cast<std::size_t>(n + m)];
  }
  double row_cost(const SE2SpectrumPlan& plan) const override { return 2.0 * plan.dimension(); }
  cd orientation_coefficient(int n) const override {
    const cd shift = std::polar(1.0, n * nominal_angle_);
    return model_ ? shift * model_->fourier_coefficient(n) : shift;
  }
  std::string identity_key() const override {
    // describe() names the family and parameters; three coefficients guard against a model
    // whose description leaves a parameter out.
    if (!model_) return "joint;" + exact_text({nominal_angle_}) + "exact";
    const cd c1 = model_->fourier_coefficient(1), c2 = model_->fourier_coefficient(2),
             c3 = model_->fourier_coefficient(3);
    return "joint;" +
           exact_text(
               {nominal_angle_, c1.real(), c1.imag(), c2.real(), c2.imag(), c3.real(), c3.imag()}) +
           model_->describe().dump();
  }
  TranslationMoments translation_moments() const override { return {}; }  // t = 0
  ExpCoordinateMoments exp_coordinate_moments() const override {
    ExpCoordinateMoments out;  // xi = (0, 0, e)
    if (!model_) return out;
    const AngleErrorMoments e = angle_error_moments(*model_);
    out.mean(2) = e.mean;
    out.covariance(2, 2) = e.variance;
    return out;
  }

 private:
  double nominal_angle_;
  AngleErrorModelPtr model_;
  // F_nn = e^{i n theta0} c_n for |n| <= band, filled once per band limit.
  std::shared_ptr<const std::vector<cd>> coefficients(int band) const {
    return coefficients_.get(band, [this](int n) { return orientation_coefficient(n); });
  }
  BandTable coefficients_;
};

/// A fixed element h. F(p) = U(h^{-1}, p) with entries
///   conj(u_nm(h, p)) = (-i)^(m-n) exp(i [m theta_h + (n-m) phi_h]) J_{m-n}(p r_h).
class FixedTransform final : public SE2Factor {
 public:
  explicit FixedTransform(const SE2& h) : h_(h), r_(h.r()), phi_(h.phi()) {}

  SE2 nominal() const override { return h_; }
  SE2 sample(Rng&) const override { return h_; }
  bool deterministic() const override { return true; }
  std::vector<WeightedPose> enumerate(int) const override { return {{h_, 1.0}}; }

  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t k,
                      Eigen::MatrixXcd& out) const override {
    // entry(m, n) = beta_m J_{m-n}(p r) alpha^{-n}, with the phase tables of apply_right_nodes().
    const int band = plan.band_limit();
    const BesselTable& bessel = plan.translation_bessel(r_);
    const auto betas = phases_beta(band);
    const auto scales = phases_scale(band);
    out.resize(plan.dimension(), plan.dimension());
    for (int n = -band; n <= band; ++n) {
      const cd column_scale = (*scales)[static_cast<std::size_t>(n + band)];
      for (int m = -band; m <= band; ++m)
        out(m + band, n + band) = (*betas)[static_cast<std::size_t>(m + band)] *
                                  (bessel.signed_order(k, m - n) * column_scale);
    }
  }

  void apply_right(const SE2SpectrumPlan& plan, Eigen::MatrixXcd& rows) const override {
    apply_right_nodes(plan, 0, rows);
  }

  void apply_right_nodes(const SE2SpectrumPlan& plan, std::size_t first_node,
                         Eigen::MatrixXcd& rows) const override {
    // entry(m, n) = (-i)^(m-n) e^{-i (m-n) phi} e^{i m theta} J_{m-n}(p r)
    //             = beta_m J_{m-n}(p r) alpha^{-n},
    // alpha = -i e^{-i phi}, beta_m = alpha^m e^{i m theta} (phases_beta, phases_scale),
    // so v F = ((v .* beta) J_toeplitz) .* alpha^{-n}: a real Toeplitz product per node between
    // two diagonal scalings, done column by column over the block's nodes at once. Two bands
    // keep it short: orders |m - n| beyond the block's translation bandwidth have
    // |J_{m-n}(p_k r)| < kNegligibleBessel, and columns m whose entries are all below
    // kNegligibleRowEntry are dropped (rows are bounded by 1 in modulus, so either changes an
    // entry by about 1e-18 at most). Rows of real densities' spectra (the position row) have
    // v_{-n} = (-1)^n conj(v_n), and so does v F: when the block's rows have it exactly, only
    // n >= 0 is summed and the rest mirrored.
    const int band = plan.band_limit();
    const auto d = static_cast<int>(rows.cols());
    const auto nodes = static_cast<std::size_t>(rows.rows());
    std::vector<char> live(static_cast<std::size_t>(d), 0);
    int lo = d, hi = -1;
    constexpr double kNegligibleSquare = kNegligibleRowEntry * kNegligibleRowEntry;
    for (int c = 0; c < d; ++c) {
      // Live at the first entry that is not negligible (a NaN counts as live: it must propagate).
      const cd* column = rows.col(c).data();
      for (std::size_t i = 0; i < nodes; ++i) {
        const double re = column[i].real(), im = column[i].imag();
        if (!(re * re + im * im < kNegligibleSquare)) {
          live[static_cast<std::size_t>(c)] = 1;
          lo = std::min(lo, c);
          hi = std::max(hi, c);
          break;
        }
      }
    }
    if (hi < 0) {
      rows.setZero();
      return;
    }
    const int width = plan.translation_bandwidth(r_, first_node, nodes);
    const Eigen::MatrixXd& bessel = plan.translation_bessel_signed(r_);  // column j + 2M: J_j
    const auto stride = static_cast<std::size_t>(bessel.rows());
    const double* bessel_block = bessel.data() + first_node;
    const auto betas = phases_beta(band);
    const auto scales = phases_scale(band);
    // Left uninitialised: only live columns of re/im are read, and every output column of
    // sum_re/sum_im from `first` to `out_hi` is written before it is read.
    using Scratch = std::vector<double, detail::DefaultInitAllocator<double>>;
    Scratch re(static_cast<std::size_t>(d) * nodes), im(re.size());
    for (int c = lo; c <= hi; ++c) {
      if (!live[static_cast<std::size_t>(c)]) continue;
      const cd beta = (*betas)[static_cast<std::size_t>(c)];
      detail::scale_complex_split(reinterpret_cast<const double*>(rows.col(c).data()), nodes,
                                  beta.real(), beta.imag(),
                                  re.data() + static_cast<std::size_t>(c) * nodes,
                                  im.data() + static_cast<std::size_t>(c) * nodes);
    }
    bool symmetric = lo + hi == 2 * band;
    for (int n = 1; symmetric && n <= hi - band; ++n)
      symmetric = detail::is_mirror_complex(
          reinterpret_cast<const double*>(rows.col(band + n).data()), nodes, n % 2 ? -1.0 : 1.0,
          reinterpret_cast<const double*>(rows.col(band - n).data()));
    const int out_lo = std::max(0, lo - width), out_hi = std::min(d - 1, hi + width);
    rows.leftCols(out_lo).setZero();
    rows.rightCols(d - 1 - out_hi).setZero();
    const int first = symmetric ? std::max(out_lo, band) : out_lo;
    Scratch sum_re(re.size()), sum_im(re.size());
    detail::banded_toeplitz(re.data(), im.data(), live, lo, hi, width, bessel_block, stride, band,
                            nodes, first, out_hi, sum_re.data(), sum_im.data());
    for (int c_out = first; c_out <= out_hi; ++c_out) {
      const cd scale = (*scales)[static_cast<std::size_t>(c_out)];
      detail::scale_complex_join(sum_re.data() + static_cast<std::size_t>(c_out) * nodes,
                                 sum_im.data() + static_cast<std::size_t>(c_out) * nodes, nodes,
                                 scale.real(), scale.imag(),
                                 reinterpret_cast<double*>(rows.col(c_out).data()));
    }
    if (symmetric)
      for (int n = 1; n <= out_hi - band; ++n)
        detail::mirror_complex(reinterpret_cast<const double*>(rows.col(band + n).data()), nodes,
                               n % 2 ? -1.0 : 1.0,
                               reinterpret_cast<double*>(rows.col(band - n).data()));
  }
  double row_cost(const SE2SpectrumPlan& plan) const override {
    const double d = plan.dimension();
    return d * (2.0 * (2.0 * plan.translation_bandwidth(r_) + 1.0) + 12.0);
  }
  std::string identity_key() const override {
    return "fixed;" + exact_text({h_.x(), h_.y(), h_.theta()});
  }
  TranslationMoments translation_moments() const override {
    const cd t(h_.x(), h_.y()), turn = std::polar(1.0, h_.theta());
    return {t, std::norm(t), t * t, std::conj(t) * turn, t * turn, std::abs(t)};
  }
  ExpCoordinateMoments exp_coordinate_moments() const override { return {}; }
  cd orientation_coefficient(int n) const override { return std::polar(1.0, n * h_.theta()); }

 private:
  // alpha = e^{-i (phi + pi/2)}: beta_m = alpha^m e^{i m theta} = e^{i m (theta - phi - pi/2)} and
  // alpha^{-n} = e^{i n (phi + pi/2)}, each filled once per band limit.
  std::shared_ptr<const std::vector<cd>> phases_beta(int band) const {
    const double turn = phi_ + 0.5 * std::numbers::pi;
    return beta_.get(band, [&](int m) { return std::polar(1.0, m * (h_.theta() - turn)); });
  }
  std::shared_ptr<const std::vector<cd>> phases_scale(int band) const {
    const double turn = phi_ + 0.5 * std::numbers::pi;
    return scale_.get(band, [&](int n) { return std::polar(1.0, n * turn); });
  }

  SE2 h_;
  double r_, phi_;
  BandTable beta_, scale_;
};

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InvalidInput(field, "must be finite");
}

}  // namespace

void SE2Factor::apply_right_nodes(const SE2SpectrumPlan& plan, std::size_t first_node,
                                  Eigen::MatrixXcd& rows) const {
  Eigen::MatrixXcd f;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    fourier_matrix(plan, first_node + static_cast<std::size_t>(i), f);
    const Eigen::RowVectorXcd row = rows.row(i) * f;
    rows.row(i) = row;
  }
}

void SE2Factor::apply_left(const SE2SpectrumPlan& plan, std::size_t k,
                           Eigen::MatrixXcd& product) const {
  Eigen::MatrixXcd f;
  fourier_matrix(plan, k, f);
  product = (f * product).eval();
}

double SE2Factor::row_cost(const SE2SpectrumPlan& plan) const {
  const double d = plan.dimension();
  return 4.0 * d * d;
}

SE2FactorPtr make_joint_rotation(double nominal_angle, AngleErrorModelPtr model) {
  require_finite(nominal_angle, "nominal_angle");
  return std::make_shared<JointRotation>(nominal_angle, std::move(model));
}

SE2FactorPtr make_fixed_transform(const SE2& h) {
  require_finite(h.x(), "transform.x");
  require_finite(h.y(), "transform.y");
  require_finite(h.theta(), "transform.theta");
  return std::make_shared<FixedTransform>(h);
}

TranslationMoments SE2Factor::translation_moments() const {
  TranslationMoments out;
  const auto values =
      deterministic() ? std::vector<WeightedPose>{{nominal(), 1.0}} : enumerate(1024);
  for (const auto& v : values) {
    const cd t(v.pose.x(), v.pose.y()), turn = std::polar(1.0, v.pose.theta());
    out.mean += v.weight * t;
    out.abs2 += v.weight * std::norm(t);
    out.square += v.weight * t * t;
    out.conj_rotated += v.weight * std::conj(t) * turn;
    out.rotated += v.weight * t * turn;
    out.max_radius = std::max(out.max_radius, std::abs(t));
  }
  return out;
}

ExpCoordinateMoments SE2Factor::exp_coordinate_moments() const {
  ExpCoordinateMoments out;
  if (deterministic()) return out;
  const SE2 inverse = nominal().inverse();
  const auto values = enumerate(1024);
  for (const auto& v : values) out.mean += v.weight * se2_log(inverse * v.pose);
  for (const auto& v : values) {
    const Eigen::Vector3d d = se2_log(inverse * v.pose) - out.mean;
    out.covariance += v.weight * d * d.transpose();
  }
  return out;
}

}  // namespace kinerr
