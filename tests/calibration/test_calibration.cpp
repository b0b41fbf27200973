// Calibration of Model 4 against Model 1 (docs/calibration.md, issue 6): the oscillation measure in
// closed form, the coefficient edits, C_r(V), and NLopt tuning on the reference car.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "steercal/calibration/crv.hpp"
#include "steercal/calibration/tuning.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "vehicle_fixtures.hpp"

namespace steercal::calibration {
namespace {

// Under the sanitizers (tests/CMakeLists.txt) the runs of C_r(V) and of the tuning take RK4's
// 20 ms step, the paper's, in place of 10 ms: half the work, and the same assertions.
#ifdef STEERCAL_SANITIZED
constexpr double kRunStep = 0.02;
#else
constexpr double kRunStep = 0.01;
#endif

std::vector<double> times(double dt, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = i * dt;
  return t;
}

TEST(OscillationMeasure, ButterworthHighPassInClosedForm) {
  // Forward and backward, |H|⁴ of a 2nd-order Butterworth: 1/(1 + (fc/f)⁴)², so a sine far
  // above the cut-off keeps its energy A²T/2, one at the cut-off keeps a quarter, and one far
  // below loses nearly all of it.
  const double dt = 1e-3, fc = 4.0;
  const std::vector<double> t = times(dt, 20001);
  for (const double f : {40.0, 4.0, 0.4}) {
    std::vector<double> x(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) x[i] = std::sin(2 * std::numbers::pi * f * t[i]);
    const double gain = 1.0 / std::pow(1.0 + std::pow(fc / f, 4), 2);
    // The digital filter's pre-warped response at f (bilinear transform).
    const double warped =
        std::tan(std::numbers::pi * f * dt) / std::tan(std::numbers::pi * fc * dt);
    const double digital = 1.0 / std::pow(1.0 + std::pow(1.0 / warped, 4), 2);
    const double energy = highFrequencyEnergy(t, x, fc), full = signalEnergy(t, x);
    EXPECT_NEAR(full, 10.0, 1e-3);
    EXPECT_NEAR(energy / full, digital, 0.01) << "f = " << f << " Hz";
    EXPECT_NEAR(digital, gain, 0.01);
  }
  EXPECT_THROW(highFrequencyEnergy(t, std::vector<double>(t.size()), 600.0),
               std::invalid_argument);  // above Nyquist
  std::vector<double> uneven = t;
  uneven[5] += 3e-4;
  EXPECT_THROW(highFrequencyEnergy(uneven, std::vector<double>(t.size()), 4.0),
               std::invalid_argument);
}

TEST(SteeringSetEdits, ScalingTheRollTermsLeavesTheRestAndTheMirror) {
  const VehicleSpec spec = testing::referenceCar();
  const SteeringSet eq20 = testing::fittedEq20(spec);
  const SteeringSet scaled = scaledRollTerms(eq20, {2.0, 0.5, 1.5, 0.0, 3.0, -1.0, 0.25, 1.0});
  for (std::size_t s = 0; s < 2; ++s) {
    const double mirror = s == 0 ? 1.0 : -1.0;
    // At zero roll the functions are unchanged; with roll they are not.
    EXPECT_EQ(scaled[s]->delta.value(0.02, mirror * 0.01, 0.0),
              eq20[s]->delta.value(0.02, mirror * 0.01, 0.0));
    EXPECT_NE(scaled[s]->delta.value(0.02, mirror * 0.01, 0.05),
              eq20[s]->delta.value(0.02, mirror * 0.01, 0.05));
  }
  // The right wheel stays the mirror image of the left: δ_R(z, r, φ) = −δ_L(z, −r, −φ).
  for (auto [z, r, phi] : {std::tuple{0.02, 0.01, 0.05}, {-0.03, -0.02, 0.03}})
    EXPECT_NEAR(scaled[1]->delta.value(z, r, phi), -scaled[0]->delta.value(z, -r, -phi), 2e-4)
        << "the fitted pair mirrors to this accuracy before scaling: "
        << eq20[1]->delta.value(z, r, phi) + eq20[0]->delta.value(z, -r, -phi);
  EXPECT_THROW(scaledRollTerms(eq20, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(scaledRollTerms(testing::fittedSet(spec, testing::demoGrid(), fit::Form::Eq19),
                               std::vector<double>(8, 1.0)),
               std::invalid_argument);
}

TEST(Crv, FittedCorrectionReducesModel4sYawRateErrorAt100Kph) {
  const VehicleSpec spec = testing::referenceCar();
  const SteeringSet eq19 = testing::fittedSet(spec, testing::demoGrid(), fit::Form::Eq19);
  CrvOptions options;
  options.speeds_kph = {70, 85, 100, 115, 130};
  options.simulation.dt = kRunStep;
  const CrvResult result = fitCrv(spec, eq19, testing::referenceManeuver(), options);
  ASSERT_EQ(result.points.size(), 5u);
  fmt::print(
      "{}\nC_r(V) = {:.5g} {:+.5g} V {:+.5g} V² {:+.5g} V³; cubic residual RMS {:.3g} rad/m\n",
      result.tendency.c_str(), result.c[0], result.c[1], result.c[2], result.c[3],
      result.cubic_rms_residual);
  // The cubic through the points, to 2 % of C_r's range over the speeds (C_r crosses zero
  // near 115 km/h on this car, so a bound relative to each point would be meaningless).
  double largest = 0.0;
  for (const CrvPoint& p : result.points) largest = std::max(largest, std::abs(p.cr));
  for (const CrvPoint& p : result.points) {
    fmt::print(
        "{:>5.0f} km/h: C_r {:.4f} rad/m (cubic {:.4f}); yaw error {:.2f} % -> {:.2f} %, ay {:.2f} "
        "% -> {:.2f} %\n",
        p.speed_kph, p.cr, p.cubic_cr, 100 * p.yaw_error_uncorrected, 100 * p.yaw_error_corrected,
        100 * p.ay_error_uncorrected, 100 * p.ay_error_corrected);
    EXPECT_LT(std::abs(p.cubic_cr - p.cr), 0.02 * largest) << p.speed_kph << " km/h";
  }
  const CrvPoint& at100 = result.points[2];
  ASSERT_EQ(at100.speed_kph, 100.0);
  EXPECT_NE(at100.cr, 0.0);
  EXPECT_LT(at100.yaw_error_corrected, 0.5 * at100.yaw_error_uncorrected);
  EXPECT_LT(at100.ay_error_corrected, at100.ay_error_uncorrected);
}

TEST(Crv, RejectsTooFewSpeedsAndOtherForms) {
  const VehicleSpec spec = testing::referenceCar();
  CrvOptions options;
  options.speeds_kph = {80, 100, 120};
  EXPECT_THROW(fitCrv(spec, testing::fittedSet(spec, testing::demoGrid(), fit::Form::Eq19),
                      testing::referenceManeuver(), options),
               std::invalid_argument);
  options.speeds_kph = {60, 80, 100, 120};
  EXPECT_THROW(fitCrv(spec, testing::fittedEq20(spec), testing::referenceManeuver(), options),
               std::invalid_argument);
}

class TuningOnTheReferenceCar : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = new VehicleSpec(testing::referenceCar());
    // The functions the demo and the pipeline fit, on the full rack travel.
    eq20_ = new SteeringSet(testing::fittedSet(*spec_, testing::demoGrid(), fit::Form::Eq20));
    options_ = new TuningOptions;
    // BOBYQA under the augmented Lagrangian; COBYLA, the default, on the compact car below.
    options_->algorithm = TuningAlgorithm::Bobyqa;
    options_->max_evaluations = 60;
    options_->simulation.dt = kRunStep;
    training_ = new ReferenceRuns(
        referenceRuns(*spec_,
                      {dynamics::loadManeuverFile(testing::kManeuvers + "step-steer-100kph.yaml"),
                       dynamics::loadManeuverFile(testing::kManeuvers + "ramp-steer-100kph.yaml")},
                      options_->simulation));
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
    delete training_;
    delete options_;
    delete eq20_;
    delete spec_;
  }
  // Tuned on first use: ctest runs each test in a process of its own, and IsDeterministic
  // does not need this run.
  static const TuningResult& result() {
    if (result_ == nullptr)
      result_ = new TuningResult(tuneModel4(*spec_, *eq20_, *training_, *options_, holdout()));
    return *result_;
  }
  static const ReferenceRuns& holdout() {
    static const ReferenceRuns runs = referenceRuns(
        *spec_, {dynamics::loadManeuverFile(testing::kManeuvers + "sine-steer-80kph.yaml")},
        options_->simulation);
    return runs;
  }
  static VehicleSpec* spec_;
  static SteeringSet* eq20_;
  static TuningOptions* options_;
  static ReferenceRuns* training_;
  static TuningResult* result_;
};
VehicleSpec* TuningOnTheReferenceCar::spec_ = nullptr;
SteeringSet* TuningOnTheReferenceCar::eq20_ = nullptr;
TuningOptions* TuningOnTheReferenceCar::options_ = nullptr;
ReferenceRuns* TuningOnTheReferenceCar::training_ = nullptr;
TuningResult* TuningOnTheReferenceCar::result_ = nullptr;

TEST_F(TuningOnTheReferenceCar, HalvesTheTrainingObjective) {
  const TuningResult& r = result();
  fmt::print("objective {:.5f} -> {:.5f} in {} evaluations ({})\n", r.untuned.objective,
             r.tuned.objective, r.evaluations, r.termination.c_str());
  for (std::size_t k = 0; k < r.after.size(); ++k)
    fmt::print("  {} = {:.4f}\n", r.parameter_names[k].c_str(), r.after[k]);
  EXPECT_LE(r.tuned.objective, 0.5 * r.untuned.objective);
  EXPECT_EQ(r.failed_evaluations, 0);
  for (double x : r.after) {
    EXPECT_GE(x, options_->scale_min);
    EXPECT_LE(x, options_->scale_max);
  }
}

TEST_F(TuningOnTheReferenceCar, HeldOutSineSteerDoesNotGetWorse) {
  const ReferenceRuns holdout = referenceRuns(
      *spec_, {dynamics::loadManeuverFile(testing::kManeuvers + "sine-steer-80kph.yaml")},
      options_->simulation);
  const Evaluation before = evaluateModel4(*spec_, *eq20_, holdout, *options_);
  const Evaluation after = evaluateModel4(*spec_, result().functions, holdout, *options_);
  fmt::print("held-out sine steer: weighted error {:.4f} -> {:.4f}\n", before.cases[0].weighted,
             after.cases[0].weighted);
  EXPECT_LE(after.cases[0].weighted, before.cases[0].weighted);
}

/// The tuned set's ay and yaw-rate errors are no larger than the untuned's on every case.
void expectNeverWorseOnAyOrYawRate(const Evaluation& untuned, const Evaluation& tuned,
                                   const char* set) {
  ASSERT_EQ(untuned.cases.size(), tuned.cases.size());
  for (std::size_t k = 0; k < tuned.cases.size(); ++k)
    for (std::size_t c : kGuardedChannels) {
      fmt::print("{} {}: {} {:.3f}% -> {:.3f}%\n", set, k, kTunedChannels[c],
                 100 * untuned.cases[k].rms_over_peak[c], 100 * tuned.cases[k].rms_over_peak[c]);
      EXPECT_LE(tuned.cases[k].rms_over_peak[c], untuned.cases[k].rms_over_peak[c] + 1e-9)
          << set << " case " << k << ", " << kTunedChannels[c];
    }
}

/// The parameters reported on a bound are exactly those within 0.1 % of the range of one.
void expectBoundsReported(const TuningResult& r, const TuningOptions& options) {
  for (std::size_t k = 0; k < r.after.size(); ++k) {
    const bool cr = r.parameter_names[k] == "delta.cr";
    const double lower = cr ? options.cr_min : options.scale_min,
                 upper = cr ? options.cr_max : options.scale_max, span = upper - lower;
    const bool on_bound = r.after[k] - lower <= 1e-3 * span || upper - r.after[k] <= 1e-3 * span;
    const bool reported = std::find(r.on_bounds.begin(), r.on_bounds.end(), r.parameter_names[k]) !=
                          r.on_bounds.end();
    EXPECT_EQ(on_bound, reported) << r.parameter_names[k] << " = " << r.after[k];
  }
}

TEST_F(TuningOnTheReferenceCar, IsNeverWorseOnAyOrYawRateOnTrainingOrHeldOutManeuvers) {
  const TuningResult& r = result();
  expectNeverWorseOnAyOrYawRate(r.untuned, r.tuned, "training");
  ASSERT_EQ(r.holdout_tuned.cases.size(), 1u);
  expectNeverWorseOnAyOrYawRate(r.holdout_untuned, r.holdout_tuned, "held out");
  expectBoundsReported(r, *options_);
}

// The compact car's Model 4 has a roll error that tuning eq. 20's roll terms can only trade
// for ay and yaw-rate error (docs/calibration.md): the constraint must forbid the trade.
TEST(TuningOnTheCompactCar, NeverBuysRollWithYaw) {
  const VehicleSpec spec = loadVehicleFile(STEERCAL_SOURCE_DIR "/data/vehicles/compact.yaml");
  const SweepGrid grid{{-0.07, 0.07, 41}, testing::demoGrid().height, testing::demoGrid().roll};
  const SteeringSet eq20 = testing::fittedSet(spec, grid, fit::Form::Eq20);
  TuningOptions options;
  options.max_evaluations = 40;
  options.simulation.dt = kRunStep;
  options.algorithm = TuningAlgorithm::Cobyla;
  options.tune_cr = true;  // the steer gain's own error, free too
  options.tune_front_anti_roll_bar = true;
  const ReferenceRuns training = referenceRuns(
      spec, {dynamics::loadManeuverFile(testing::kManeuvers + "step-steer-100kph.yaml")},
      options.simulation);
  const ReferenceRuns holdout = referenceRuns(
      spec, {dynamics::loadManeuverFile(testing::kManeuvers + "sine-steer-80kph.yaml")},
      options.simulation);
  const TuningResult r = tuneModel4(spec, eq20, training, options, holdout);
  fmt::print("objective {:.5f} -> {:.5f}, {} ({} constraints active)\n", r.untuned.objective,
             r.tuned.objective, r.termination, r.active_constraints.size());
  EXPECT_LE(r.tuned.objective, r.untuned.objective);
  expectNeverWorseOnAyOrYawRate(r.untuned, r.tuned, "training");
  expectNeverWorseOnAyOrYawRate(r.holdout_untuned, r.holdout_tuned, "held out");
  expectBoundsReported(r, options);
  // The anti-roll bar reaches roll without going through ay and yaw: the objective falls,
  // and roll with it (41 % of peak untuned on the step steer).
  EXPECT_LT(r.tuned.objective, 0.5 * r.untuned.objective);
  EXPECT_LT(r.tuned.cases[0].rms_over_peak[3], 0.5 * r.untuned.cases[0].rms_over_peak[3]);
}

TEST(TuningParameters, CrIsEq19sCorrectionOnBothSteerFunctions) {
  const VehicleSpec& spec = testing::referenceCar();
  const SteeringSet eq20 = testing::fittedEq20(spec);
  std::vector<double> x(8, 1.0);
  EXPECT_EQ(tuningParameterNames(true).back(), "delta.cr");
  x.push_back(-2.5);  // rad/m
  const SteeringSet tuned = scaledRollTerms(eq20, x);
  for (std::size_t s = 0; s < 2; ++s) {
    for (double r : {-0.02, 0.004, 0.03}) {
      // −C_r·sign(r)|r|(1 − e^{−|r|/r0}), r0 = 1 mm, on δ; γ untouched.
      const double g = r * (1.0 - std::exp(-std::abs(r) / 1e-3));
      EXPECT_NEAR(tuned[s]->delta.value(0.01, r, 0.02) - eq20[s]->delta.value(0.01, r, 0.02),
                  2.5 * g, 1e-14);
      EXPECT_EQ(tuned[s]->gamma.value(0.01, r, 0.02), eq20[s]->gamma.value(0.01, r, 0.02));
    }
  }
  // The mirror identity holds with it: the term is odd in r.
  const fit::SteeringFunction right =
      fit::mirroredAcrossCentreline(tuned[0]->delta, fit::Target::Delta);
  EXPECT_NEAR(right.value(0.01, 0.02, 0.03), tuned[1]->delta.value(0.01, 0.02, 0.03), 1e-9);
}

TEST(TuningParameters, ASetsFrontAntiRollBarIsTheOneModel4Runs) {
  const VehicleSpec& spec = testing::referenceCar();
  const SteeringSet eq20 = testing::fittedEq20(spec);
  const dynamics::Maneuver maneuver = testing::referenceManeuver();
  dynamics::SimulationOptions options{dynamics::IntegratorKind::RungeKutta4, 0.01};
  TuningOptions tuning;
  tuning.tune_front_anti_roll_bar = true;
  std::vector<double> x(8, 1.0);
  x.push_back(2.0);
  const SteeringSet stiffer = tunedSet(eq20, x, tuning, spec.front.anti_roll_bar.stiffness);
  ASSERT_TRUE(stiffer[1]->front_anti_roll_bar_stiffness);
  EXPECT_EQ(*stiffer[1]->front_anti_roll_bar_stiffness, 2.0 * spec.front.anti_roll_bar.stiffness);
  VehicleSpec stiffer_car = spec;
  stiffer_car.front.anti_roll_bar.stiffness *= 2.0;
  const auto roll = [&](const VehicleSpec& car, const SteeringSet& set) {
    return dynamics::simulate(car, dynamics::VehicleModelKind::Model4, maneuver, options,
                              copied(set))
        .column("roll_rad");
  };
  // The set's bar is the car's: the same bits as the car with that bar, and less roll.
  const std::vector<double> with_set = roll(spec, stiffer);
  EXPECT_EQ(with_set, roll(stiffer_car, eq20));
  EXPECT_LT(std::abs(with_set.back()), 0.98 * std::abs(roll(spec, eq20).back()));
  // A scale of 1 is the vehicle file's bar.
  x.back() = 1.0;
  EXPECT_EQ(roll(spec, tunedSet(eq20, x, tuning, spec.front.anti_roll_bar.stiffness)),
            roll(spec, eq20));
}

TEST_F(TuningOnTheReferenceCar, AddsNoOscillationByThePenaltysOwnMeasure) {
  const TuningResult& r = result();
  for (std::size_t k = 0; k < r.tuned.cases.size(); ++k) {
    fmt::print("{}: oscillation {:.3g} -> {:.3g}\n", training_->maneuvers[k].name.c_str(),
               r.untuned.cases[k].oscillation, r.tuned.cases[k].oscillation);
    EXPECT_LE(r.tuned.cases[k].oscillation, std::max(r.untuned.cases[k].oscillation, 1e-3));
  }
}

TEST_F(TuningOnTheReferenceCar, IsDeterministic) {
  TuningOptions short_run = *options_;
  short_run.max_evaluations = 20;
  const TuningResult a = tuneModel4(*spec_, *eq20_, *training_, short_run);
  const TuningResult b = tuneModel4(*spec_, *eq20_, *training_, short_run);
  EXPECT_EQ(a.after, b.after);
  EXPECT_EQ(a.tuned.objective, b.tuned.objective);
  short_run.algorithm = TuningAlgorithm::Crs2;
  short_run.seed = 7;
  const TuningResult c = tuneModel4(*spec_, *eq20_, *training_, short_run);
  const TuningResult d = tuneModel4(*spec_, *eq20_, *training_, short_run);
  EXPECT_EQ(c.after, d.after);
  EXPECT_LE(c.tuned.objective, c.untuned.objective);
}

}  // namespace
}  // namespace steercal::calibration
