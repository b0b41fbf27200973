#include "steercal/calibration/crv.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "steercal/calibration/comparison.hpp"
#include "steercal/calibration/response_error.hpp"
#include "steercal/calibration/tuning.hpp"
#include "steercal/common/worker_pool.hpp"

namespace steercal::calibration {
namespace {

constexpr double kKph = 1.0 / 3.6;

double steadyMean(const dynamics::SimulationResult& run, const char* channel) {
  const std::vector<double> t = run.column("t_s"), v = run.column(channel);
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 0.8 * t.back()) {
      sum += v[i];
      ++count;
    }
  return sum / count;
}

/// Model 4's yaw-rate and lateral-acceleration residuals against Model 1 at a constant C_r.
struct ConstantCrResiduals {
  const VehicleSpec& spec;
  const SteeringSet& eq19;
  const dynamics::Maneuver& maneuver;
  const dynamics::SimulationOptions& options;
  const dynamics::SimulationResult& reference;
  int* runs;

  bool operator()(double const* const* parameters, double* residuals) const {
    ++*runs;
    try {
      const dynamics::SimulationResult run =
          dynamics::simulate(spec, dynamics::VehicleModelKind::Model4, maneuver, options,
                             withCorrection(eq19, {parameters[0][0], 0.0, 0.0, 0.0}));
      const std::size_t n = reference.rows.size();
      rmsOverPeak(run, reference, "yaw_rate_radps", residuals);
      rmsOverPeak(run, reference, "ay_mps2", residuals + n);
      return true;
    } catch (const dynamics::SimulationError&) {
      return false;  // Ceres shortens the step
    }
  }
};

struct CubicResidual {
  double speed, cr;
  template <typename T>
  bool operator()(const T* c, T* residual) const {
    residual[0] = c[0] + speed * (c[1] + speed * (c[2] + speed * c[3])) - cr;
    return true;
  }
};

double cubicAt(const std::array<double, 4>& c, double v) {
  return c[0] + v * (c[1] + v * (c[2] + v * c[3]));
}

}  // namespace

dynamics::Maneuver maneuverAtSpeed(const dynamics::Maneuver& maneuver, double speed_kph,
                                   double input_scale) {
  dynamics::Maneuver m = maneuver;
  m.initial_speed = speed_kph * kKph;
  dynamics::InputProfile& s = m.steering;
  s.value *= input_scale;
  s.amplitude *= input_scale;
  for (double& v : s.table_values) v *= input_scale;
  if (!s.table_values.empty()) s.table = NaturalCubicSpline(s.table_times, s.table_values);
  m.name = fmt::format("{} at {:g} km/h", maneuver.name.c_str(), speed_kph) +
           (input_scale != 1.0 ? fmt::format(", steering x{:.3g}", input_scale) : std::string());
  return m;
}

CrvResult fitCrv(const VehicleSpec& spec, const SteeringSet& eq19,
                 const dynamics::Maneuver& maneuver, const CrvOptions& options) {
  std::vector<double> distinct;
  for (double kph : options.speeds_kph) {
    if (!(std::isfinite(kph) && kph > 0.0))
      throw std::invalid_argument(
          fmt::format("C_r(V): speed {:g} km/h: expected a finite speed above zero", kph));
    if (std::find(distinct.begin(), distinct.end(), kph) == distinct.end()) distinct.push_back(kph);
  }
  if (distinct.size() < 4)
    throw std::invalid_argument("C_r(V) is a cubic: it needs four or more distinct speeds, got " +
                                std::to_string(distinct.size()));
  if (maneuver.torqueSteered())
    throw std::invalid_argument(
        "C_r(V) corrects the rack's steer, so it is fitted with the rack "
        "driven; " +
        maneuver.source + " steers by the steering wheel's torque");
  if (options.hold_lateral_acceleration &&
      maneuver.steering.shape != dynamics::SteeringShape::RampStep)
    throw std::invalid_argument(
        "C_r(V) holds a steady lateral acceleration, so it needs a ramp-step maneuver; " +
        maneuver.source +
        " is not one (or run its input unchanged, without holding the lateral acceleration)");
  checkWholeSteps({maneuver}, options.simulation.dt);
  for (const auto& wheel : eq19)
    if (wheel->delta.form() != fit::Form::Eq19)
      throw std::invalid_argument(
          std::string("C_r(V) belongs to eq. 19; the steer-angle files are ") +
          fit::formName(wheel->delta.form()));
  CrvResult result;
  const SteeringSet uncorrected = withCorrection(eq19, {0.0, 0.0, 0.0, 0.0});
  const double reference_kph = maneuver.initial_speed / kKph;
  // The lateral acceleration every speed is held at.
  const double target_ay =
      !options.hold_lateral_acceleration ? 0.0
      : options.lateral_acceleration > 0.0
          ? options.lateral_acceleration
          : std::abs(steadyMean(dynamics::simulate(spec, dynamics::VehicleModelKind::Model1,
                                                   maneuver, options.simulation),
                                "ay_mps2"));
  if (options.hold_lateral_acceleration && !(target_ay > 0.1))
    throw std::invalid_argument(fmt::format(
        "C_r(V): a steady lateral acceleration of {:.3g} m/s² is too small to fit against",
        target_ay));
  // Each speed is independent: fit them in parallel, one task per speed, on the cores.
  // Each speed's Model 1 run and held maneuver, kept for the check with the cubic below.
  const std::size_t speed_count = options.speeds_kph.size();
  std::vector<dynamics::SimulationResult> references(speed_count);
  std::vector<dynamics::Maneuver> held_maneuvers(speed_count);
  result.points = parallelMap(speed_count, [&](std::size_t k) {
    const double kph = options.speeds_kph[k];
    CrvPoint p;
    p.speed_kph = kph;
    p.speed_mps = kph * kKph;
    p.input_scale = options.hold_lateral_acceleration ? std::pow(reference_kph / kph, 2) : 1.0;
    // The speed is held, so that each C_r belongs to one speed (the car would coast down).
    const auto atSpeed = [&](double scale) {
      dynamics::Maneuver held = maneuverAtSpeed(maneuver, kph, scale);
      held.speed_hold = true;
      return held;
    };
    dynamics::Maneuver m = atSpeed(p.input_scale);
    dynamics::SimulationResult reference;
    if (options.hold_lateral_acceleration) {
      // (V_m/V)² is the kinematic guess; Model 1's understeer and the tyres' limit move the
      // steady ay away from the target, so correct the scale on Model 1's own runs, and
      // halve it when the run fails (the car leaving its geometry's range).
      for (int attempt = 0;; ++attempt) {
        std::string failure;
        try {
          reference =
              dynamics::simulate(spec, dynamics::VehicleModelKind::Model1, m, options.simulation);
        } catch (const std::runtime_error& e) {
          failure = e.what();
        }
        if (!failure.empty()) {
          if (attempt >= 5)
            throw std::runtime_error(fmt::format("C_r at {:g} km/h: Model 1 fails on the maneuver "
                                                 "even with its steering x{:.3g}: ",
                                                 kph, p.input_scale) +
                                     failure);
          p.input_scale *= 0.5;
        } else {
          const double ay = std::abs(steadyMean(reference, "ay_mps2"));
          if (std::abs(ay / target_ay - 1.0) < 0.03) break;
          if (attempt >= 5)
            throw std::runtime_error(
                fmt::format("C_r at {:g} km/h: Model 1 reaches a steady {:.3g} m/s² (steering "
                            "x{:.3g}), not the {:.3g} "
                            "m/s² asked for; ask for less lateral acceleration",
                            kph, ay, p.input_scale, target_ay));
          p.input_scale *= target_ay / ay;
        }
        m = atSpeed(p.input_scale);
      }
    } else {
      reference =
          dynamics::simulate(spec, dynamics::VehicleModelKind::Model1, m, options.simulation);
    }
    dynamics::SimulationResult plain;
    try {
      plain = dynamics::simulate(spec, dynamics::VehicleModelKind::Model4, m, options.simulation,
                                 copied(uncorrected));
    } catch (const dynamics::SimulationError& e) {
      throw std::runtime_error(
          fmt::format(
              "C_r at {:g} km/h: Model 4 without C_r fails on the maneuver (steering x{:.3g}): ",
              kph, p.input_scale) +
          e.what());
    }
    p.model4_range_warnings = plain.warning_count;
    p.yaw_error_uncorrected = rmsOverPeak(plain, reference, "yaw_rate_radps");
    p.ay_error_uncorrected = rmsOverPeak(plain, reference, "ay_mps2");
    p.steady_yaw_gain_error_uncorrected =
        steadyMean(plain, "yaw_rate_radps") / steadyMean(reference, "yaw_rate_radps") - 1.0;
    double cr = 0.0;
    ceres::Problem problem;
    auto* cost = new ceres::DynamicNumericDiffCostFunction<ConstantCrResiduals, ceres::CENTRAL>(
        new ConstantCrResiduals{spec, uncorrected, m, options.simulation, reference,
                                &p.model4_runs});
    cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(2 * reference.rows.size()));
    problem.AddResidualBlock(cost, nullptr, &cr);
    problem.SetParameterLowerBound(&cr, 0, -options.max_abs_cr);
    problem.SetParameterUpperBound(&cr, 0, options.max_abs_cr);
    ceres::Solver::Options solver;
    solver.max_num_iterations = 20;
    solver.function_tolerance = 1e-10;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw std::runtime_error(fmt::format("C_r at {:g} km/h: the fit failed: ", kph) +
                               summary.message);
    p.cr = cr;
    references[k] = std::move(reference);
    held_maneuvers[k] = std::move(m);
    return p;
  });

  ceres::Problem cubic;
  for (const CrvPoint& p : result.points)
    cubic.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CubicResidual, 1, 4>(new CubicResidual{p.speed_mps, p.cr}),
        nullptr, result.c.data());
  ceres::Solver::Options solver;
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = 1e-16;
  solver.gradient_tolerance = 1e-16;
  solver.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &cubic, &summary);
  double sum = 0.0;
  for (CrvPoint& p : result.points) {
    p.cubic_cr = cubicAt(result.c, p.speed_mps);
    const double d = p.cubic_cr - p.cr;
    sum += d * d;
    result.cubic_max_residual = std::max(result.cubic_max_residual, std::abs(d));
  }
  result.cubic_rms_residual = std::sqrt(sum / static_cast<double>(result.points.size()));

  // What remains with the cubic, speed by speed (C_r now follows the run's speed).
  const SteeringSet corrected = withCorrection(eq19, result.c);
  parallelFor(speed_count, [&](std::size_t k) {
    const dynamics::SimulationResult run =
        dynamics::simulate(spec, dynamics::VehicleModelKind::Model4, held_maneuvers[k],
                           options.simulation, copied(corrected));
    result.points[k].yaw_error_corrected = rmsOverPeak(run, references[k], "yaw_rate_radps");
    result.points[k].ay_error_corrected = rmsOverPeak(run, references[k], "ay_mps2");
  });

  const CrvPoint* nearest = &result.points.front();
  for (const CrvPoint& p : result.points)
    if (std::abs(p.speed_kph - reference_kph) < std::abs(nearest->speed_kph - reference_kph))
      nearest = &p;
  const double gain = nearest->steady_yaw_gain_error_uncorrected;
  // −C_r·g(r) changes the steer gain ∂δ/∂r by −C_r: it takes steer angle away when C_r has
  // the gain's sign (the paper's, with +r steering left, is positive).
  const double steer_gain = uncorrected[0]->delta.evaluate(0.0, 0.0, 0.0).d_dr;
  result.tendency = fmt::format(
      "Without C_r, Model 4 with eq. 19 {} at {:g} km/h: its steady yaw-rate gain is {:+.1f} % of "
      "Model 1's. "
      "C_r there is {:.3g} rad/m, which {} steer angle (the design steer gain dδ/dr is {:.3g} "
      "rad/m).",
      gain > 0.0 ? "oversteers" : "understeers", nearest->speed_kph, 100.0 * gain, nearest->cr,
      nearest->cr * steer_gain > 0.0 ? "takes away" : "adds", steer_gain);
  return result;
}

}  // namespace steercal::calibration
