#include "kinerr/se2/exact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

/// Gauss-Kronrod 7/15 on [-1, 1]: Kronrod nodes (x[0] = 0, then +-x[i]) and weights; the Gauss
/// rule uses the odd-indexed nodes. Standard published values (Kronrod's extension of the
/// 7-point Gauss-Legendre rule).
constexpr std::array<double, 8> kKronrodNodes = {
    0.000000000000000000000000000000000e+00, 2.077849550078984676006894037732449e-01,
    4.058451513773971669066064120769615e-01, 5.860872354676911302941448382587296e-01,
    7.415311855993944398638647732807884e-01, 8.648644233597690727897127886409262e-01,
    9.491079123427585245261896840478513e-01, 9.914553711208126392068546975263285e-01};
constexpr std::array<double, 8> kKronrodWeights = {
    2.094821410847278280129991748917143e-01, 2.044329400752988924141619992346491e-01,
    1.903505780647854099132564024210137e-01, 1.690047266392679028265834265985503e-01,
    1.406532597155259187451895905102379e-01, 1.047900103222501838398763225415180e-01,
    6.309209262997855329070066318920429e-02, 2.293532201052922496373200805896959e-02};
constexpr std::array<double, 4> kGaussWeights = {
    4.179591836734693877551020408163265e-01, 3.818300505051189449503697754889751e-01,
    2.797053914892766679014677714237796e-01, 1.294849661688696932706114326101810e-01};

/// Adaptive Gauss-Kronrod 7/15 of f over [a, b] with bisection where |K15 - G7| exceeds
/// max(rel |K15|, abs_floor * (b - a)).
template <class F>
double gauss_kronrod(const F& f, double a, double b, double rel, double abs_per_length, int depth) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  const double centre = f(mid);
  double kronrod = kKronrodWeights[0] * centre;
  double gauss = 0.0;
  for (int i = 1; i < 8; ++i) {
    const double dx = half * kKronrodNodes[static_cast<std::size_t>(i)];
    const double sum = f(mid - dx) + f(mid + dx);
    kronrod += kKronrodWeights[static_cast<std::size_t>(i)] * sum;
    if (i % 2 == 0) gauss += kGaussWeights[static_cast<std::size_t>(i / 2)] * sum;
  }
  gauss += kGaussWeights[0] * centre;
  kronrod *= half;
  gauss *= half;
  const double error = std::abs(kronrod - gauss);
  if (!(error > std::max(rel * std::abs(kronrod), abs_per_length * (b - a))) || depth <= 0)
    return kronrod;
  return gauss_kronrod(f, a, mid, rel, abs_per_length, depth - 1) +
         gauss_kronrod(f, mid, b, rel, abs_per_length, depth - 1);
}

constexpr int kMaxBisections = 30;
constexpr int kCoarseSamples = 16;       // samples per half that place the initial panels
constexpr double kWidthsPerPanel = 4.0;  // each angle moves at most this many widths per panel
constexpr int kMaxPanels = 256;

/// Angular width of a joint density from its first Fourier coefficient: the circular standard
/// deviation sqrt(-2 ln |c_1|) (the standard deviation for a wrapped normal), clipped to [1e-6,
/// pi].
double circular_width(const AngleErrorModel& model) {
  const double c1 = std::abs(model.fourier_coefficient(1));
  if (!(c1 > 0.0)) return pi;
  if (c1 >= 1.0) return 1e-6;
  return std::clamp(std::sqrt(-2.0 * std::log(c1)), 1e-6, pi);
}

}  // namespace

/// A joint density evaluated in the hot loop of the position quadrature: wrapped normals by the
/// few 2 pi images that matter (the same function as WrappedNormal::pdf to rounding), other
/// models through AngleErrorModel::pdf.
class SE2ExactDensity::JointPdf {
  static constexpr double kImageCut = 40.0;

 public:
  explicit JointPdf(AngleErrorModelPtr model) : model_(std::move(model)) {
    if (const auto* wn = dynamic_cast<const WrappedNormal*>(model_.get());
        wn && wn->stddev() < 2.5) {
      const double s = wn->stddev();
      inverse_variance_ = 0.5 / (s * s);
      normalisation_ = 1.0 / (std::sqrt(2 * pi) * s);
      // Images k with (2|k| - 1) pi < 9 s: beyond them exp(-z^2/2) < e^{-40} of the peak.
      images_ = std::max(1, static_cast<int>(std::ceil((9.0 * s / pi + 1.0) / 2.0)));
    }
  }
  double operator()(double e) const {
    if (images_ == 0) return model_->pdf(e);
    const double w = e - 2 * pi * std::nearbyint(e / (2 * pi));
    // The nearest image's exponent exceeds the k = 0 term's by 4 pi a (pi - |w|) (a: the inverse
    // variance / 2); past kImageCut every image adds less than e^-kImageCut ~ 4e-18 of the k = 0
    // term, below half an ulp, so the sum is the k = 0 term alone (the hot case for narrow joints).
    if (4.0 * pi * inverse_variance_ * (pi - std::abs(w)) > kImageCut)
      return normalisation_ * std::exp(-inverse_variance_ * w * w);
    // Otherwise the images whose exponent is within kImageCut of the k = 0 term's (usually the
    // nearest one only).
    double sum = 0.0;
    for (int k = -images_; k <= images_; ++k) {
      const double z = w + 2 * pi * k;
      if (k == 0 || inverse_variance_ * (z * z - w * w) <= kImageCut)
        sum += std::exp(-inverse_variance_ * z * z);
    }
    return normalisation_ * sum;
  }

 private:
  AngleErrorModelPtr model_;
  int images_ = 0;
  double inverse_variance_ = 0.0, normalisation_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
double CanonicalChain::reach() const {
  double sum = 0.0;
  for (const auto& j : joints) sum += j.length;
  return sum;
}

std::size_t CanonicalChain::position_joints() const {
  std::size_t count = joints.size();
  while (count > 0 && joints[count - 1].length == 0.0) --count;
  return count;
}

Provenance CanonicalChain::describe() const {
  Provenance j{{"base", {base.x(), base.y(), base.theta()}},
               {"final_rotation_rad", final_rotation}};
  j["joints"] = Provenance::array();
  for (const auto& joint : joints)
    j["joints"].push_back({{"nominal_rad", joint.nominal},
                           {"length", joint.length},
                           {"link", joint.link_index},
                           {"joint_error", joint.model->describe()}});
  return j;
}

CanonicalChain canonical_chain(const SE2Chain& chain) {
  chain.validate();
  CanonicalChain canonical;
  SE2 fixed = chain.base;  // fixed transform since the last random joint (or since the base)
  double carried = 0.0;    // rotation carried into the next joint's nominal angle
  bool started = false;
  auto close_joint = [&](const SE2& h) {
    CanonicalJoint& joint = canonical.joints.back();
    const double alpha = (h.x() == 0.0 && h.y() == 0.0) ? 0.0 : std::atan2(h.y(), h.x());
    joint.nominal = wrap_angle(joint.nominal + alpha);
    joint.length = std::hypot(h.x(), h.y());
    carried = h.theta() - alpha;
  };
  for (std::size_t i = 0; i < chain.links.size(); ++i) {
    const SE2Link& link = chain.links[i];
    const std::string name = "links[" + std::to_string(i) + "]";
    if (link.length_error)
      throw InvalidInput(name + ".length_error",
                         "the exact reference needs rigid links (a random length has no "
                         "closed-form inverse kinematics here)");
    if (link.end_frame_error)
      throw InvalidInput(name + ".end_frame_error",
                         "the exact reference needs rigid links (no end-frame errors)");
    if (link.joint_error) {
      if (!started) {
        canonical.base = fixed;
        started = true;
      } else {
        close_joint(fixed);
      }
      canonical.joints.push_back({link.nominal_angle + carried, 0.0, link.joint_error, i});
      fixed = SE2::identity();
    } else {
      fixed = fixed * SE2::rotation(link.nominal_angle);
    }
    fixed = fixed * SE2::translation(link.length, 0.0);
  }
  fixed = fixed * chain.tool;
  if (!started) {
    canonical.base = fixed;
    return canonical;
  }
  close_joint(fixed);
  canonical.final_rotation = wrap_angle(carried);
  return canonical;
}

// ---------------------------------------------------------------------------------------------
SE2ExactDensity::SE2ExactDensity(const SE2Chain& chain, ExactOptions options)
    : canonical_(canonical_chain(chain)), options_(options) {
  for (const auto& joint : canonical_.joints)
    pdfs_.push_back(std::make_shared<JointPdf>(joint.model));
  if (!(options.relative_tolerance >= 1e-15 && options.relative_tolerance <= 1e-2))
    throw InvalidInput("exact.relative_tolerance", "must lie in [1e-15, 1e-2]");
  if (options.threads < 0) throw InvalidInput("exact.threads", "must be >= 0");
  position_joints_ = canonical_.position_joints();
  const auto& j = canonical_.joints;
  if (position_joints_ < 2 || position_joints_ > 3)
    throw InvalidInput("exact",
                       "an exact position density is available for chains with two or "
                       "three random joints that move the end point; this chain has " +
                           std::to_string(position_joints_));
  if (!(j[0].length > 0.0) || !(j[1].length > 0.0))
    throw InvalidInput("exact",
                       "the exact reference needs nonzero distances between the first "
                       "three random joint axes (two random joints in a row add up)");
  full_available_ = j.size() == 3;
  for (const auto& joint : j) widths_.push_back(circular_width(*joint.model));

  // Orientation: theta = base.theta + sum_j (nu_j + e_j) + omega.
  double shift = canonical_.base.theta() + canonical_.final_rotation;
  for (const auto& joint : j) shift += joint.nominal;
  int negligible_in_a_row = 0;
  for (int n = 0; n < kMaxOrientationTerms && negligible_in_a_row < 8; ++n) {
    std::complex<double> c = std::polar(1.0, n * shift);
    for (const auto& joint : j) c *= joint.model->fourier_coefficient(n);
    orientation_coefficients_.push_back(c);
    negligible_in_a_row = std::abs(c) < 1e-17 ? negligible_in_a_row + 1 : 0;
  }
}

namespace {

/// 2R inverse kinematics of a wrist point at distance d (given through the accurate factors
/// b^2 - d^2 and d^2 - a^2) in direction `direction`: elbow angle q2 >= 0 and the two shoulder
/// angles. Returns l1 l2 |sin q2| = sqrt((b^2 - d^2)(d^2 - a^2)) / 2.
struct Elbow {
  double q2 = 0.0;
  double q1_up = 0.0, q1_down = 0.0;
  double jacobian = 0.0;
};

/// The part of inverse_2r() that depends on the wrist distance only: q2, the shoulder's offset
/// from the wrist direction and the Jacobian. With tan(q2 / 2) = sqrt((b^2 - d^2) / (d^2 - a^2)),
/// sin q2 and cos q2 follow from the two factors without evaluating trigonometric functions
/// (their sum is b^2 - a^2 = 4 l1 l2).
struct ElbowShape {
  double q2 = 0.0, offset = 0.0, jacobian = 0.0;
  Elbow towards(double direction) const {
    return {q2, direction - offset, direction + offset, jacobian};  // elbow angles +q2, -q2
  }
};

ElbowShape elbow_shape(double l1, double l2, double b2_minus_d2, double d2_minus_a2) {
  ElbowShape e;
  const double root_b = std::sqrt(b2_minus_d2), root_a = std::sqrt(d2_minus_a2);
  e.q2 = 2.0 * std::atan2(root_b, root_a);
  e.jacobian = 0.5 * root_b * root_a;
  const double sum = b2_minus_d2 + d2_minus_a2;
  const double s = 2.0 * root_b * root_a / sum, c = (d2_minus_a2 - b2_minus_d2) / sum;
  e.offset = std::atan2(l2 * s, l1 + l2 * c);
  return e;
}

Elbow inverse_2r(double l1, double l2, double direction, double b2_minus_d2, double d2_minus_a2) {
  return elbow_shape(l1, l2, b2_minus_d2, d2_minus_a2).towards(direction);
}

/// wrap_angle() for the hot loops: the same angle in [-pi, pi] without std::remainder's cost
/// (only its magnitude is used, so the two ends need not be told apart).
double fast_wrap(double angle) { return angle - 2.0 * pi * std::nearbyint(angle / (2.0 * pi)); }

}  // namespace

double SE2ExactDensity::position_2r(double x, double y) const {
  const auto& j = canonical_.joints;
  const double l1 = j[0].length, l2 = j[1].length;
  const double d = std::hypot(x, y);
  const double a = std::abs(l1 - l2), b = l1 + l2;
  if (d > b || d < a) return 0.0;
  const Elbow e = inverse_2r(l1, l2, std::atan2(y, x), (b - d) * (b + d), (d - a) * (d + a));
  const JointPdf& f1 = *pdfs_[0];
  const JointPdf& f2 = *pdfs_[1];
  const double sum = f1(e.q1_up - j[0].nominal) * f2(e.q2 - j[1].nominal) +
                     f1(e.q1_down - j[0].nominal) * f2(-e.q2 - j[1].nominal);
  return sum / e.jacobian;
}

double SE2ExactDensity::position_3r(double x, double y) const {
  const auto& j = canonical_.joints;
  const double l1 = j[0].length, l2 = j[1].length, l3 = j[2].length;
  const double a = std::abs(l1 - l2), b = l1 + l2;
  const double r = std::hypot(x, y);
  const double phi = std::atan2(y, x);
  const JointPdf& f1 = *pdfs_[0];
  const JointPdf& f2 = *pdfs_[1];
  const JointPdf& f3 = *pdfs_[2];
  const double nu1 = j[0].nominal, nu2 = j[1].nominal, nu3 = j[2].nominal;
  const double tolerance = options_.relative_tolerance;
  const double reach = l1 + l2 + l3;
  const double abs_floor = 1e-3 * tolerance / (pi * reach * reach);

  // Sum over the two elbow branches of f1 f2 f3 for the link-3 angle t (end point (x, y)), with
  // the wrist at distance d given through its accurate factors.
  auto branches = [&](double t, const Elbow& e) {
    return f1(e.q1_up - nu1) * f2(e.q2 - nu2) * f3(t - e.q1_up - e.q2 - nu3) +
           f1(e.q1_down - nu1) * f2(-e.q2 - nu2) * f3(t - e.q1_down + e.q2 - nu3);
  };

  if (r <= 1e-300 * reach) {
    // The wrist circles the base at distance l3 whatever the link-3 angle: no singularity.
    if (l3 >= b || l3 <= a) return 0.0;
    const double b2_minus_d2 = (b - l3) * (b + l3), d2_minus_a2 = (l3 - a) * (l3 + a);
    const double jacobian = 0.5 * std::sqrt(b2_minus_d2 * d2_minus_a2);
    const ElbowShape shape = elbow_shape(l1, l2, b2_minus_d2, d2_minus_a2);
    auto integrand = [&](double t) { return branches(t, shape.towards(t + pi)); };
    const double w = *std::min_element(widths_.begin(), widths_.end());
    const int panels = std::clamp(static_cast<int>(std::ceil(2 * pi / w)), 4, kMaxPanels);
    double sum = 0.0;
    for (int k = 0; k < panels; ++k)
      sum += gauss_kronrod(integrand, -pi + 2 * pi * k / panels, -pi + 2 * pi * (k + 1) / panels,
                           tolerance, abs_floor * jacobian, kMaxBisections);
    return sum / jacobian;
  }

  // Link-3 angle t = phi +- psi; the wrist distance obeys d^2 = A - B u with u = cos psi.
  const double B = 2.0 * l3 * r;
  // u_b = (A - b^2)/B and u_a = (A - a^2)/B, through their distances to -1 and +1.
  const double ub_plus_1 = (r + l3 - b) * (r + l3 + b) / B;   // ((r + l3)^2 - b^2) / B
  const double ub_minus_1 = (r - l3 - b) * (r - l3 + b) / B;  // ((r - l3)^2 - b^2) / B
  const double ua_minus_1 = (r - l3 - a) * (r - l3 + a) / B;  // ((r - l3)^2 - a^2) / B
  const double ua_plus_1 = (r + l3 - a) * (r + l3 + a) / B;   // ((r + l3)^2 - a^2) / B
  if (ub_minus_1 >= 0.0 || ua_plus_1 <= 0.0) return 0.0;  // support [max(ub,-1), min(ua,1)] empty
  const bool left_is_ub = ub_plus_1 >= 0.0;               // u2 = u_b (else u2 = -1)
  const bool right_is_ua = ua_minus_1 <= 0.0;             // u3 = u_a (else u3 = +1)
  // Interval length L = u3 - u2 and the gaps to the outer roots u1 < u2, u4 > u3.
  const double u2 = left_is_ub ? -1.0 + ub_plus_1 : -1.0;
  const double u3 = right_is_ua ? 1.0 + ua_minus_1 : 1.0;
  const double length = u3 - u2;
  if (!(length > 0.0)) return 0.0;
  const double tiny = 1e-300;
  const double gap_left = std::max(std::abs(ub_plus_1), tiny);    // u2 - u1
  const double gap_right = std::max(std::abs(ua_minus_1), tiny);  // u4 - u3

  // Everything the integrand needs at a node, from tl = u - u2 and tr = u3 - u.
  auto configuration = [&](double tl, double tr, auto&& visit) {
    const double u_minus_ub = tl + (left_is_ub ? 0.0 : gap_left);
    const double one_plus_u = tl + (left_is_ub ? gap_left : 0.0);
    const double ua_minus_u = tr + (right_is_ua ? 0.0 : gap_right);
    const double one_minus_u = tr + (right_is_ua ? gap_right : 0.0);
    const double root_minus = std::sqrt(std::max(one_minus_u, 0.0));
    const double root_plus = std::sqrt(std::max(one_plus_u, 0.0));
    const double psi = 2.0 * std::atan2(root_minus, root_plus);
    // Both wrists lie at the same distance: one elbow shape for the two configurations.
    const ElbowShape shape =
        elbow_shape(l1, l2, B * std::max(u_minus_ub, 0.0), B * std::max(ua_minus_u, 0.0));
    // cos psi = u and sin psi = sqrt((1 - u)(1 + u)) >= 0, from the accurate factors.
    const double sp = root_minus * root_plus;
    const double cp = 0.5 * (std::max(one_plus_u, 0.0) - std::max(one_minus_u, 0.0));
    // wrist w = e^{i phi} (r - l3 e^{+-i psi}): directions phi -+ turn
    const double turn = std::atan2(l3 * sp, r - l3 * cp);
    for (const double sign : {1.0, -1.0}) visit(phi + sign * psi, shape.towards(phi - sign * turn));
  };
  auto total_f = [&](double tl, double tr) {
    double sum = 0.0;
    configuration(tl, tr, [&](double t, const Elbow& e) { sum += branches(t, e); });
    return sum;
  };
  // The four inverse-kinematics configurations' joint angles divided by the joint widths.
  auto angles = [&](double tl, double tr, std::array<double, 12>& out) {
    int c = 0;
    configuration(tl, tr, [&](double t, const Elbow& e) {
      const double q[2][3] = {{e.q1_up, e.q2, t - e.q1_up - e.q2},
                              {e.q1_down, -e.q2, t - e.q1_down + e.q2}};
      for (int k = 0; k < 2; ++k, ++c)
        for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(3 * c + i)] = q[k][i];
    });
  };

  const double prefactor = 2.0 * (2.0 / B);  // ds-measure 2, H = (2/B) F
  double total = 0.0;
  for (int half = 0; half < 2; ++half) {
    const double gap = half == 0 ? gap_left : gap_right;
    const double s_max = std::asinh(std::sqrt(0.5 * length / gap));
    auto nodes = [&](double s, double& tl, double& tr) {
      const double sh = std::sinh(s);
      const double t = gap * sh * sh;
      if (half == 0) {
        tl = t;
        tr = length - t;
      } else {
        tr = t;
        tl = length - t;
      }
    };
    auto integrand = [&](double s) {
      double tl, tr;
      nodes(s, tl, tr);
      // The singular pair of factors at this half's end is absorbed by the substitution; the
      // other pair stays: (u3 - u)(u4 - u) on the left, (u - u2)(u - u1) on the right.
      const double remaining = half == 0 ? tr * (tr + gap_right) : tl * (tl + gap_left);
      return prefactor * total_f(tl, tr) / std::sqrt(remaining);
    };
    auto scaled_angles = [&](double s, std::array<double, 12>& out) {
      double tl, tr;
      nodes(s, tl, tr);
      angles(tl, tr, out);
    };
    // Panels from the coarse angle sweep, measured in joint widths.
    std::vector<double> breaks{0.0};
    {
      std::array<double, 12> previous{}, current{};
      scaled_angles(0.0, previous);
      double arc = 0.0, next = kWidthsPerPanel, s_previous = 0.0;
      for (int k = 1; k <= kCoarseSamples; ++k) {
        const double s = s_max * k / kCoarseSamples;
        scaled_angles(s, current);
        double step = 0.0;
        for (int c = 0; c < 4; ++c) {
          double moved = 0.0;
          for (int i = 0; i < 3; ++i) {
            const auto idx = static_cast<std::size_t>(3 * c + i);
            moved += std::abs(fast_wrap(current[idx] - previous[idx])) /
                     widths_[static_cast<std::size_t>(i)];
          }
          step = std::max(step, moved);
        }
        while (arc + step >= next && static_cast<int>(breaks.size()) < kMaxPanels) {
          breaks.push_back(s_previous + (next - arc) / step * (s - s_previous));
          next += kWidthsPerPanel;
        }
        arc += step;
        previous = current;
        s_previous = s;
      }
      if (breaks.back() < s_max) breaks.push_back(s_max);
      if (breaks.size() < 3) breaks = {0.0, 0.5 * s_max, s_max};
    }
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
      if (breaks[k + 1] > breaks[k])
        total += gauss_kronrod(integrand, breaks[k], breaks[k + 1], tolerance, abs_floor,
                               kMaxBisections);
  }
  return total;
}

double SE2ExactDensity::canonical_position(double x, double y) const {
  return position_joints_ == 2 ? position_2r(x, y) : position_3r(x, y);
}

double SE2ExactDensity::position(double x, double y) const {
  const SE2 local = canonical_.base.inverse() * SE2(x, y, 0.0);
  return canonical_position(local.x(), local.y());
}

double SE2ExactDensity::full(double x, double y, double theta) const {
  if (!full_available_)
    throw InvalidInput("exact.full",
                       "the full density rho(x, y, theta) needs exactly three random "
                       "joints (with two the pose lies on a surface of SE(2))");
  const SE2 g =
      canonical_.base.inverse() * SE2(x, y, theta) * SE2::rotation(-canonical_.final_rotation);
  const auto& j = canonical_.joints;
  const double l1 = j[0].length, l2 = j[1].length, l3 = j[2].length;
  const double t = g.theta();
  const double wx = g.x() - l3 * std::cos(t), wy = g.y() - l3 * std::sin(t);
  const double d = std::hypot(wx, wy);
  const double a = std::abs(l1 - l2), b = l1 + l2;
  if (d > b || d < a) return 0.0;
  const Elbow e = inverse_2r(l1, l2, std::atan2(wy, wx), (b - d) * (b + d), (d - a) * (d + a));
  const JointPdf &f1 = *pdfs_[0], &f2 = *pdfs_[1], &f3 = *pdfs_[2];
  const double up =
      f1(e.q1_up - j[0].nominal) * f2(e.q2 - j[1].nominal) * f3(t - e.q1_up - e.q2 - j[2].nominal);
  const double down = f1(e.q1_down - j[0].nominal) * f2(-e.q2 - j[1].nominal) *
                      f3(t - e.q1_down + e.q2 - j[2].nominal);
  return (up + down) / e.jacobian;
}

double SE2ExactDensity::orientation(double theta) const {
  double sum = 0.5 * orientation_coefficients_[0].real();
  for (std::size_t n = 1; n < orientation_coefficients_.size(); ++n)
    sum += (orientation_coefficients_[n] * std::polar(1.0, -static_cast<double>(n) * theta)).real();
  return sum / pi;
}

std::vector<double> SE2ExactDensity::singular_radii() const {
  const auto& j = canonical_.joints;
  const double l1 = j[0].length, l2 = j[1].length;
  if (position_joints_ == 2) return {std::abs(l1 - l2), l1 + l2};
  const double l3 = j[2].length, a = std::abs(l1 - l2);
  const auto [inner, outer] = support_radii();
  return {outer, inner, std::abs(l1 + l2 - l3), l3 + a, std::abs(l3 - a)};
}

std::pair<double, double> SE2ExactDensity::support_radii() const {
  const auto& j = canonical_.joints;
  double sum = 0.0, longest = 0.0;
  for (std::size_t k = 0; k < position_joints_; ++k) {
    sum += j[k].length;
    longest = std::max(longest, j[k].length);
  }
  return {std::max(0.0, 2.0 * longest - sum), sum};
}

GridDensity SE2ExactDensity::cell_averages(const GridDensity& grid, int points_per_axis) const {
  if (grid.kind != GridKind::cartesian_xy || grid.axes.size() != 2)
    throw InvalidInput("grid", "exact cell averages need a cartesian_xy grid with axes (x, y)");
  if (points_per_axis < 1 || points_per_axis > 16)
    throw InvalidInput("points_per_axis", "must be in [1, 16]");
  std::vector<double> nodes, weights, fine_nodes, fine_weights;
  gauss_legendre_rule(points_per_axis, nodes, weights);
  gauss_legendre_rule(kSingularCellNodes, fine_nodes, fine_weights);
  GridDensity out = grid;
  out.allocate();
  for (const auto& axis : out.axes) axis.validate();
  const Axis &ax = out.axes[0], &ay = out.axes[1];
  const auto p = static_cast<std::size_t>(points_per_axis);
  const Eigen::Vector2d centre = canonical_.base.translation();
  const std::vector<double> radii = singular_radii();
  // Plain names, not a structured binding: clang 14 cannot capture those in the lambdas below.
  const std::pair<double, double> support = support_radii();
  const double inner = support.first, outer = support.second;
  // A cell crosses a circle |x - centre| = R when R lies between its nearest and farthest point.
  auto crosses_a_singular_circle = [&](double xc, double yc) {
    const double hx = 0.5 * ax.step, hy = 0.5 * ay.step;
    const double dx = std::abs(xc - centre.x()), dy = std::abs(yc - centre.y());
    const double near = std::hypot(std::max(dx - hx, 0.0), std::max(dy - hy, 0.0));
    const double far = std::hypot(dx + hx, dy + hy);
    return std::any_of(radii.begin(), radii.end(), [&](double r) { return near <= r && r <= far; });
  };
  // The cell's integral as an iterated Gauss-Legendre rule whose inner ranges are clipped to the
  // support annulus inner <= |x - centre| <= outer, so the jumps at its edges fall on the ranges'
  // ends instead of inside a rule. The inner variable is the one across which the circles run
  // (x in cells east or west of the centre, where they are nearly parallel to y): clipped along
  // the other axis, the outer integrand would end in a square root where a circle's tangent is
  // parallel to the inner axis.
  auto clipped_cell_integral = [&](double xc, double yc) {
    const bool inner_is_y = std::abs(yc - centre.y()) > std::abs(xc - centre.x());
    const double u_centre = inner_is_y ? centre.x() : centre.y();
    const double v_centre = inner_is_y ? centre.y() : centre.x();
    const double u_step = inner_is_y ? ax.step : ay.step, v_step = inner_is_y ? ay.step : ax.step;
    const double u0 = (inner_is_y ? xc : yc) - 0.5 * u_step;
    const double v0 = (inner_is_y ? yc : xc) - 0.5 * v_step, v1 = v0 + v_step;
    auto density = [&](double u, double v) { return inner_is_y ? position(u, v) : position(v, u); };
    auto inner_integral = [&](double u, double lo, double hi) {
      if (!(hi > lo)) return 0.0;
      double sum = 0.0;
      for (std::size_t b = 0; b < fine_nodes.size(); ++b)
        sum += fine_weights[b] * density(u, 0.5 * (lo + hi) + 0.5 * (hi - lo) * fine_nodes[b]);
      return 0.5 * (hi - lo) * sum;
    };
    double sum = 0.0;
    for (std::size_t a = 0; a < fine_nodes.size(); ++a) {
      const double u = u0 + 0.5 * u_step * (1.0 + fine_nodes[a]);
      const double du = u - u_centre;
      if (std::abs(du) >= outer) continue;
      const double half_outer = std::sqrt((outer - du) * (outer + du));
      const double lo = std::max(v0, v_centre - half_outer),
                   hi = std::min(v1, v_centre + half_outer);
      double integral = inner_integral(u, lo, hi);
      if (std::abs(du) < inner) {  // the annulus' hole: |v - v_centre| < half_inner
        const double half_inner = std::sqrt((inner - du) * (inner + du));
        integral -= inner_integral(u, std::max(lo, v_centre - half_inner),
                                   std::min(hi, v_centre + half_inner));
      }
      sum += 0.5 * u_step * fine_weights[a] * integral;
    }
    return sum;
  };
  detail::parallel_for(out.size(), resolve_threads(options_.threads), [&](std::size_t i) {
    const double xc = ax.value(i / ay.count), yc = ay.value(i % ay.count);
    double mean = 0.0;
    if (crosses_a_singular_circle(xc, yc)) {
      mean = clipped_cell_integral(xc, yc) / (ax.step * ay.step);
    } else {
      // Smooth inside the cell: the weights sum to 2 per axis, so the mean is the sum / 4.
      for (std::size_t a = 0; a < p; ++a)
        for (std::size_t b = 0; b < p; ++b)
          mean += weights[a] * weights[b] *
                  position(xc + 0.5 * ax.step * nodes[a], yc + 0.5 * ay.step * nodes[b]);
      mean *= 0.25;
    }
    out.values[i] = mean;
  });
  out.method = "exact";
  out.sampling = "cell averages (" + std::to_string(points_per_axis) + " x " +
                 std::to_string(points_per_axis) + " Gauss-Legendre; " +
                 std::to_string(kSingularCellNodes) + " x " + std::to_string(kSingularCellNodes) +
                 " clipped to the support on singular circles)";
  out.parameters["exact"] = {
      {"relative_tolerance", options_.relative_tolerance},
      {"canonical_chain", canonical_.describe()},
      {"cell_rule", "tensor Gauss-Legendre; iterated, clipped to the support, on singular circles"},
      {"points_per_axis", points_per_axis},
      {"singular_cell_nodes", kSingularCellNodes}};
  return out;
}

GridDensity SE2ExactDensity::on_grid(const GridDensity& grid) const {
  GridDensity out = grid;
  out.allocate();
  for (const auto& axis : out.axes) axis.validate();
  const int threads = resolve_threads(options_.threads);
  switch (grid.kind) {
    case GridKind::cartesian_xy: {
      if (out.axes.size() != 2) throw InvalidInput("grid", "a cartesian_xy grid needs axes (x, y)");
      const Axis &ax = out.axes[0], &ay = out.axes[1];
      detail::parallel_for(out.size(), threads, [&](std::size_t i) {
        out.values[i] = position(ax.value(i / ay.count), ay.value(i % ay.count));
      });
      break;
    }
    case GridKind::polar_rphi: {
      if (out.axes.size() != 2) throw InvalidInput("grid", "a polar_rphi grid needs axes (r, phi)");
      const Axis &ar = out.axes[0], &ap = out.axes[1];
      if (ar.value(0) < 0.0) throw InvalidInput("grid.r.start", "must be >= 0");
      detail::parallel_for(out.size(), threads, [&](std::size_t i) {
        const double r = ar.value(i / ap.count), phi = ap.value(i % ap.count);
        out.values[i] = position(r * std::cos(phi), r * std::sin(phi));
      });
      break;
    }
    case GridKind::orientation: {
      if (out.axes.size() != 1) throw InvalidInput("grid", "an orientation grid needs one axis");
      for (std::size_t i = 0; i < out.size(); ++i)
        out.values[i] = orientation(out.axes[0].value(i));
      break;
    }
    case GridKind::cartesian_xytheta: {
      if (out.axes.size() != 3)
        throw InvalidInput("grid", "a cartesian_xytheta grid needs axes (x, y, theta)");
      if (!full_available_) full(0.0, 0.0, 0.0);  // throws the explanation
      const Axis &ax = out.axes[0], &ay = out.axes[1], &at = out.axes[2];
      detail::parallel_for(out.size(), threads, [&](std::size_t i) {
        const std::size_t l = i % at.count, xy = i / at.count;
        out.values[i] = full(ax.value(xy / ay.count), ay.value(xy % ay.count), at.value(l));
      });
      break;
    }
  }
  out.method = "exact";
  out.sampling = "point values";
  out.parameters["exact"] = {
      {"relative_tolerance", options_.relative_tolerance},
      {"canonical_chain", canonical_.describe()},
      {"method", position_joints_ == 2 ? "2R change of variables (closed form)"
                                       : "3R change of variables, theta-quadrature with the "
                                         "inverse-square-root singularities substituted away"}};
  return out;
}

}  // namespace kinerr
