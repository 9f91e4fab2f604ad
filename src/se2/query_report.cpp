// Reports of the queries (compare_queries(), describe_queries(), format_queries(),
// kinerr/se2/queries.hpp).
#include "kinerr/se2/queries.hpp"

#include <algorithm>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Reports

double ReportUnits::rad_to_angle() const { return angle == "deg" ? 180.0 / pi : 1.0; }

std::vector<QueryComparison> compare_queries(const QuerySpec& spec, const QueryAnswers& a,
                                             const QueryMonteCarlo& mc) {
  std::vector<QueryComparison> out;
  auto add = [&](std::string name, double f, const Estimate& e) {
    const double se = std::max(e.standard_error, 1e-300);
    out.push_back({std::move(name), f, e.value, e.standard_error, (f - e.value) / se});
  };
  auto num = [](double v) {
    std::ostringstream s;
    s << std::setprecision(6) << v;
    return s.str();
  };
  for (std::size_t i = 0; i < a.disc.size() && i < mc.disc.size(); ++i)
    add("P(|x - x0| < " + num(a.disc[i].eps) + ")", a.disc[i].probability, mc.disc[i]);
  for (std::size_t i = 0; i < a.joint.size() && i < mc.joint.size(); ++i)
    add("P(|x - x0| < " + num(a.joint[i].eps) + ", |theta - theta0| < " + num(a.joint[i].delta) +
            " rad)",
        a.joint[i].probability, mc.joint[i]);
  for (std::size_t i = 0; i < a.radii.size() && i < mc.radii.size(); ++i)
    add("P(|x - x0| < r_" + num(a.radii[i].probability) + " = " + num(a.radii[i].radius) + ")",
        a.radii[i].probability, mc.radii[i]);
  for (std::size_t i = 0; i < a.hdr.size() && i < mc.hdr.size(); ++i)
    add("mass of HDR_" + num(a.hdr[i].probability) + " cells", a.hdr[i].mass, mc.hdr[i]);
  if (spec.moments) {
    add("mean x", a.moments.mean.x(), mc.mean_x);
    add("mean y", a.moments.mean.y(), mc.mean_y);
    add("cov xx", a.moments.covariance(0, 0), mc.cov_xx);
    add("cov xy", a.moments.covariance(0, 1), mc.cov_xy);
    add("cov yy", a.moments.covariance(1, 1), mc.cov_yy);
    add("E[1 - cos(theta - theta0)]", 1.0 - a.moments.orientation.real(),
        mc.orientation_one_minus_cos);
    add("E[sin(theta - theta0)]", a.moments.orientation.imag(), mc.orientation_sin);
  }
  return out;
}

Provenance describe_queries(const QuerySpec& spec, const QueryAnswers& a, const QueryMonteCarlo* mc,
                            const ReportUnits& units) {
  const double ang = units.rad_to_angle();
  Provenance j;
  j["units"] = {{"length", units.length}, {"angle", units.angle}};
  j["target"] = {
      {"x", spec.target.x()}, {"y", spec.target.y()}, {"theta", spec.target.theta() * ang}};
  j["frame"] = {{"x", a.frame.x()}, {"y", a.frame.y()}, {"theta", a.frame.theta() * ang}};
  j["seconds"] = a.seconds;
  auto attach = [&](Provenance& entry, double fourier, const Estimate& e) {
    entry["monte_carlo"] = e.value;
    entry["standard_error"] = e.standard_error;
    entry["z"] = (fourier - e.value) / std::max(e.standard_error, 1e-300);
  };
  for (std::size_t i = 0; i < a.disc.size(); ++i) {
    Provenance e{{"eps", a.disc[i].eps}, {"probability", a.disc[i].probability}};
    if (mc) attach(e, a.disc[i].probability, mc->disc[i]);
    j["disc"].push_back(e);
  }
  for (std::size_t i = 0; i < a.joint.size(); ++i) {
    Provenance e{{"eps", a.joint[i].eps},
                 {"delta", a.joint[i].delta * ang},
                 {"probability", a.joint[i].probability},
                 {"period", a.joint[i].period * ang},
                 {"frequencies", a.joint[i].frequencies},
                 {"truncation_estimate", a.joint[i].truncation}};
    if (mc) attach(e, a.joint[i].probability, mc->joint[i]);
    j["joint"].push_back(e);
  }
  for (std::size_t i = 0; i < a.radii.size(); ++i) {
    Provenance e{{"probability", a.radii[i].probability}, {"radius", a.radii[i].radius}};
    if (mc) {
      e["monte_carlo_probability_within"] = mc->radii[i].value;
      e["standard_error"] = mc->radii[i].standard_error;
      e["z"] = (a.radii[i].probability - mc->radii[i].value) /
               std::max(mc->radii[i].standard_error, 1e-300);
    }
    j["radii"].push_back(e);
  }
  for (std::size_t i = 0; i < a.hdr.size(); ++i) {
    Provenance e{{"probability", a.hdr[i].probability},
                 {"level", a.hdr[i].level},
                 {"area", a.hdr[i].area},
                 {"cells", a.hdr[i].cells},
                 {"fourier_mass_of_cells", a.hdr[i].mass}};
    if (mc) {
      e["monte_carlo_mass_of_cells"] = mc->hdr[i].value;
      e["standard_error"] = mc->hdr[i].standard_error;
      e["z"] = (a.hdr[i].mass - mc->hdr[i].value) / std::max(mc->hdr[i].standard_error, 1e-300);
    }
    j["hdr"].push_back(e);
  }
  if (spec.moments) {
    const auto& m = a.moments;
    const double circular_mean = spec.target.theta() + std::arg(m.orientation);
    Provenance e{
        {"support_radius", m.radius},
        {"mean", {m.mean.x(), m.mean.y()}},
        {"covariance",
         {{m.covariance(0, 0), m.covariance(0, 1)}, {m.covariance(1, 0), m.covariance(1, 1)}}},
        {"orientation_circular_mean", wrap_angle(circular_mean) * ang},
        {"orientation_circular_stddev", std::sqrt(-2.0 * std::log(std::abs(m.orientation))) * ang}};
    if (mc) {
      e["monte_carlo"] = {
          {"mean", {mc->mean_x.value, mc->mean_y.value}},
          {"covariance",
           {{mc->cov_xx.value, mc->cov_xy.value}, {mc->cov_xy.value, mc->cov_yy.value}}},
          {"orientation_circular_mean",
           wrap_angle(spec.target.theta() + std::atan2(mc->orientation_sin.value,
                                                       1.0 - mc->orientation_one_minus_cos.value)) *
               ang}};
    }
    j["moments"] = e;
  }
  if (mc) {
    j["monte_carlo"] = {{"samples", mc->samples}, {"seed", mc->seed}, {"seconds", mc->seconds}};
    double worst = 0.0;
    for (const auto& c : compare_queries(spec, a, *mc)) worst = std::max(worst, std::abs(c.z));
    j["largest_abs_z"] = worst;
  }
  return j;
}

std::string format_queries(const QuerySpec& spec, const QueryAnswers& a, const QueryMonteCarlo* mc,
                           const ReportUnits& units) {
  const double ang = units.rad_to_angle();
  const std::string& lu = units.length;
  std::ostringstream out;
  out << std::setprecision(5);
  out << "  queries about x0 = (" << spec.target.x() << ", " << spec.target.y() << ") " << lu
      << ", theta0 = " << spec.target.theta() * ang << " " << units.angle
      << (mc ? "   [Monte Carlo +- SE, z]" : "") << "\n";
  auto mc_text = [&](double f, const Estimate& e) {
    std::ostringstream s;
    s << std::setprecision(5) << "   MC " << e.value << " +- " << std::setprecision(2)
      << e.standard_error << "  z " << std::fixed << std::setprecision(1)
      << (f - e.value) / std::max(e.standard_error, 1e-300);
    return s.str();
  };
  for (std::size_t i = 0; i < a.disc.size(); ++i)
    out << "    P(|x - x0| < " << a.disc[i].eps << " " << lu << ") = " << a.disc[i].probability
        << (mc ? mc_text(a.disc[i].probability, mc->disc[i]) : "") << "\n";
  for (std::size_t i = 0; i < a.joint.size(); ++i)
    out << "    P(|x - x0| < " << a.joint[i].eps << " " << lu << ", |theta - theta0| < "
        << a.joint[i].delta * ang << " " << units.angle << ") = " << a.joint[i].probability
        << (mc ? mc_text(a.joint[i].probability, mc->joint[i]) : "") << "\n";
  for (std::size_t i = 0; i < a.radii.size(); ++i)
    out << "    radius holding " << a.radii[i].probability * 100 << " %: " << a.radii[i].radius
        << " " << lu << (mc ? mc_text(a.radii[i].probability, mc->radii[i]) : "") << "\n";
  for (std::size_t i = 0; i < a.hdr.size(); ++i)
    out << "    highest-density region " << a.hdr[i].probability * 100 << " %: area "
        << a.hdr[i].area << " " << lu << "^2, level " << a.hdr[i].level << " /" << lu << "^2"
        << (mc ? mc_text(a.hdr[i].mass, mc->hdr[i]) : "") << "\n";
  if (spec.moments) {
    const auto& m = a.moments;
    out << "    mean (" << m.mean.x() << ", " << m.mean.y() << ") " << lu << ", std ("
        << std::sqrt(m.covariance(0, 0)) << ", " << std::sqrt(m.covariance(1, 1)) << ") " << lu
        << ", corr " << m.covariance(0, 1) / std::sqrt(m.covariance(0, 0) * m.covariance(1, 1))
        << "; orientation mean " << wrap_angle(spec.target.theta() + std::arg(m.orientation)) * ang
        << " " << units.angle << ", circular std "
        << std::sqrt(-2.0 * std::log(std::abs(m.orientation))) * ang << " " << units.angle << "\n";
    if (mc)
      out << "      MC mean (" << mc->mean_x.value << ", " << mc->mean_y.value << "), std ("
          << std::sqrt(mc->cov_xx.value) << ", " << std::sqrt(mc->cov_yy.value) << ")\n";
  }
  if (mc) {
    double worst = 0.0;
    for (const auto& c : compare_queries(spec, a, *mc)) worst = std::max(worst, std::abs(c.z));
    out << "    Monte Carlo: " << mc->samples << " samples (seed " << mc->seed << "), largest |z| "
        << std::fixed << std::setprecision(2) << worst << "\n";
  }
  return out.str();
}

double family_wise_z_limit(std::size_t count, double alpha) {
  if (count == 0) throw InvalidInput("count", "must be at least 1");
  if (!(alpha > 0.0 && alpha < 1.0)) throw InvalidInput("alpha", "must lie in (0, 1)");
  // Per-comparison rate 1 - (1 - alpha)^(1/n), computed without cancellation.
  const double each = -std::expm1(std::log1p(-alpha) / static_cast<double>(count));
  return std::sqrt(2.0) * boost::math::erfc_inv(each);
}

}  // namespace kinerr
