// The SO(3) spectrum of a chain (docs/conventions.md, "SO(3) harmonic analysis").
#include "kinerr/so3/spectrum.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"

namespace kinerr {

namespace {

constexpr int kMaxBandLimit = 256;
constexpr double kRotationTol = 1e-9;  // orthonormality / unit-axis slack for user rotations

// One step of the reduced chain: the fixed rotation `rotation`, then (if joint) the joint about z
// with nominal angle theta0 and error coefficients c_{-n}, n = -L..L (no symmetry assumed).
struct Stage {
  EulerZYZ rotation;
  bool identity_beta = false;  // sin(beta) == 0 and beta == 0: D is diagonal
  bool joint = false;
  double theta0 = 0.0;
  std::vector<std::complex<double>> coefficient;  // index n + L: c_{-n}
};

Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// A rotation A with A e_z = u: A = R_z(phi) R_y(theta), u = (sin t cos p, sin t sin p, cos t).
Eigen::Matrix3d align_z_to(const Eigen::Vector3d& u) {
  const double theta = std::acos(std::clamp(u.z(), -1.0, 1.0));
  const double phi = std::atan2(u.y(), u.x());
  return rotation_from_zyz({phi, theta, 0.0});
}

void validate(const SO3FactorList& factors) {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const SO3Factor& f = factors[i];
    const std::string name = "factors[" + std::to_string(i) + "]";
    if (f.kind == SO3Factor::Kind::fixed) {
      if (!f.rotation.allFinite() ||
          (f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).norm() >
              kRotationTol ||
          std::abs(f.rotation.determinant() - 1.0) > kRotationTol)
        throw InvalidInput(name + ".rotation", "must be a rotation matrix (orthonormal, det 1)");
    } else {
      if (!f.axis.allFinite() || std::abs(f.axis.norm() - 1.0) > kRotationTol)
        throw InvalidInput(name + ".axis", "must be a unit vector");
      if (!std::isfinite(f.nominal_angle))
        throw InvalidInput(name + ".nominal_angle", "must be finite");
    }
  }
}

std::vector<Stage> reduce(const SO3FactorList& factors, int band_limit) {
  std::vector<Stage> stages;
  Eigen::Matrix3d pending = Eigen::Matrix3d::Identity();
  const auto emit = [&](Stage stage) {
    stage.rotation = zyz_from_rotation(pending);
    stage.identity_beta = stage.rotation.beta == 0.0;
    stages.push_back(std::move(stage));
  };
  for (const SO3Factor& f : factors) {
    if (f.kind == SO3Factor::Kind::fixed) {
      pending = pending * f.rotation;
    } else if (!f.error) {
      pending = pending * axis_rotation(f.axis, f.nominal_angle);
    } else {
      const Eigen::Matrix3d a = align_z_to(f.axis);
      pending = pending * a;
      Stage stage;
      stage.joint = true;
      stage.theta0 = f.nominal_angle;
      stage.coefficient.resize(static_cast<std::size_t>(2 * band_limit + 1));
      for (int n = -band_limit; n <= band_limit; ++n)
        stage.coefficient[static_cast<std::size_t>(n + band_limit)] =
            f.error->fourier_coefficient(-n);
      emit(std::move(stage));
      pending = a.transpose();
    }
  }
  emit(Stage{});
  return stages;
}

// E[D^l(R_end)] for one degree, kept as real and imaginary parts. Diagonal factors accumulate in
// `scale` (a column scaling of M) and are applied before the next dense product.
Eigen::MatrixXcd degree_product(const std::vector<Stage>& stages, const Eigen::MatrixXd& delta,
                                int l, int band_limit) {
  const int size = 2 * l + 1;
  Eigen::MatrixXd re, im, tmp;
  bool diagonal = true;  // M = diag(scale) so far
  Eigen::VectorXcd scale = Eigen::VectorXcd::Ones(size);
  const auto phase = [&](double t) {
    for (int n = -l; n <= l; ++n) scale(n + l) *= std::polar(1.0, -n * t);
  };
  const auto dense = [&](bool transposed) {
    if (diagonal) {  // M = diag(scale) Delta(^T)
      re = transposed ? delta.transpose() : delta;
      im = re;
      re = scale.real().asDiagonal() * re;
      im = scale.imag().asDiagonal() * im;
      diagonal = false;
    } else {
      for (int j = 0; j < size; ++j) {
        const double c = scale(j).real(), s = scale(j).imag();
        const Eigen::VectorXd r = re.col(j);
        re.col(j) = c * r - s * im.col(j);
        im.col(j) = s * r + c * im.col(j);
      }
      if (transposed) {
        tmp.noalias() = re * delta.transpose();
        re.swap(tmp);
        tmp.noalias() = im * delta.transpose();
        im.swap(tmp);
      } else {
        tmp.noalias() = re * delta;
        re.swap(tmp);
        tmp.noalias() = im * delta;
        im.swap(tmp);
      }
    }
    scale.setOnes();
  };
  constexpr double half_pi = std::numbers::pi / 2;
  for (const Stage& st : stages) {
    const EulerZYZ& g = st.rotation;
    if (st.identity_beta) {
      phase(g.alpha + g.gamma);
    } else {  // D(G) = Z(alpha + pi/2) Delta Z(beta) Delta^T Z(gamma - pi/2)
      phase(g.alpha + half_pi);
      dense(false);
      phase(g.beta);
      dense(true);
      phase(g.gamma - half_pi);
    }
    if (st.joint) {
      phase(st.theta0);
      for (int n = -l; n <= l; ++n)
        scale(n + l) *= st.coefficient[static_cast<std::size_t>(n + band_limit)];
    }
  }
  Eigen::MatrixXcd m(size, size);
  if (diagonal) {
    m.setZero();
    m.diagonal() = scale;
  } else {
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) m(i, j) = std::complex<double>(re(i, j), im(i, j)) * scale(j);
  }
  return m;
}

}  // namespace

SO3HarmonicPlan::SO3HarmonicPlan(int band_limit)
    : wigner_((band_limit < 0 || band_limit > kMaxBandLimit)
                  ? throw InvalidInput("band_limit",
                                       "must be in [0, " + std::to_string(kMaxBandLimit) + "]")
                  : band_limit) {}

SO3Spectrum::SO3Spectrum(std::vector<Eigen::MatrixXcd> coefficients)
    : coefficients_(std::move(coefficients)) {
  if (coefficients_.empty()) throw InvalidInput("coefficients", "must hold at least degree 0");
  for (std::size_t l = 0; l < coefficients_.size(); ++l) {
    const auto size = static_cast<Eigen::Index>(2 * l + 1);
    const std::string name = "coefficients[" + std::to_string(l) + "]";
    if (coefficients_[l].rows() != size || coefficients_[l].cols() != size)
      throw InvalidInput(name, "must be (2l+1) x (2l+1)");
    if (!coefficients_[l].allFinite()) throw InvalidInput(name, "must be finite");
  }
}

SO3Spectrum SO3Spectrum::isotropic_gaussian(int band_limit, double epsilon) {
  if (!std::isfinite(epsilon) || epsilon <= 0.0)
    throw InvalidInput("epsilon", "must be finite and > 0");
  if (band_limit < 0) throw InvalidInput("band_limit", "must be >= 0");
  std::vector<Eigen::MatrixXcd> c;
  for (int l = 0; l <= band_limit; ++l)
    c.push_back(std::exp(-0.5 * l * (l + 1.0) * epsilon) *
                Eigen::MatrixXcd::Identity(2 * l + 1, 2 * l + 1));
  return SO3Spectrum(std::move(c));
}

Eigen::Matrix3d nominal_orientation(const SO3FactorList& factors) {
  validate(factors);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (const SO3Factor& f : factors)
    r = r *
        (f.kind == SO3Factor::Kind::fixed ? f.rotation : axis_rotation(f.axis, f.nominal_angle));
  return r;
}

SO3Spectrum chain_spectrum(const SO3HarmonicPlan& plan, const SO3FactorList& factors, int threads) {
  validate(factors);
  const int band_limit = plan.band_limit();
  const std::vector<Stage> stages = reduce(factors, band_limit);
  std::vector<Eigen::MatrixXcd> out(static_cast<std::size_t>(band_limit + 1));
  // Largest degrees first: they dominate the cost, so the dynamic schedule balances.
  detail::parallel_for(out.size(), resolve_threads(threads), [&](std::size_t i) {
    const int l = band_limit - static_cast<int>(i);
    out[static_cast<std::size_t>(l)] =
        degree_product(stages, plan.wigner().delta(l), l, band_limit).adjoint();
  });
  return SO3Spectrum(std::move(out));
}

SO3Spectrum relative_error_spectrum(const SO3HarmonicPlan& plan, const SO3FactorList& factors,
                                    int threads) {
  SO3FactorList with_inverse;
  with_inverse.reserve(factors.size() + 1);
  SO3Factor inverse;
  inverse.rotation = nominal_orientation(factors).transpose();
  with_inverse.push_back(inverse);
  with_inverse.insert(with_inverse.end(), factors.begin(), factors.end());
  return chain_spectrum(plan, with_inverse, threads);
}

}  // namespace kinerr
