#pragma once
// A vehicle model run through a maneuver (DESIGN §3, §7): static setup, the initial speed
// with the wheel spins matched to it, integration, and the output channels of paper
// Fig. 2–3. Errors stop the run with the time and the state: Newton failing on the
// constraints, a diverging state, or (by option) Model 4 leaving its coefficient files'
// validity ranges.
//
// The channels are those of channels.hpp's table.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "steercal/dynamics/mbs/integrators.hpp"
#include "steercal/dynamics/vehicle/channels.hpp"
#include "steercal/dynamics/vehicle/maneuver.hpp"
#include "steercal/dynamics/vehicle/static_equilibrium.hpp"

namespace steercal::dynamics {

enum class IntegratorKind { ExplicitEuler, SemiImplicitEuler, RungeKutta4, Adaptive };
inline constexpr EnumNames<IntegratorKind, 4> kIntegratorNames{
    {{"euler", IntegratorKind::ExplicitEuler},
     {"semi-euler", IntegratorKind::SemiImplicitEuler},
     {"rk4", IntegratorKind::RungeKutta4},
     {"adaptive", IntegratorKind::Adaptive}}};
const char* integratorName(IntegratorKind kind);  // euler, semi-euler, rk4, adaptive

/// What a Model 4 run does on leaving its coefficient files' validity range.
enum class RangePolicy { Warn, Stop };
inline constexpr EnumNames<RangePolicy, 2> kRangePolicyNames{
    {{"warn", RangePolicy::Warn}, {"stop", RangePolicy::Stop}}};

struct SimulationOptions {
  IntegratorKind integrator = IntegratorKind::RungeKutta4;
  double dt = 1e-3;               // s, fixed steps; the adaptive method's first step
  double output_interval = 0.0;   // s; 0: every step (fixed), 0.01 s (adaptive)
  LongitudinalMode longitudinal = LongitudinalMode::Rolling;
  RangePolicy range_policy = RangePolicy::Warn;
  AdaptiveOptions adaptive{1e-8, 1e-10, 1e-3, 1e-12, 0.02};
};

struct SimulationResult {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  StaticEquilibrium equilibrium;
  IntegratorStatistics statistics;
  std::vector<std::string> warnings;
  /// The values of one column; throws std::out_of_range for an unknown name.
  std::vector<double> column(const std::string& name) const;
};

class SimulationError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One output row of a model at the system's last evaluation (with its q̈_i).
std::vector<double> vehicleChannels(const VehicleModel& vehicle, const VehicleForces& forces, const Embedding<double>& system,
                                    const Eigen::VectorXd& qdd_independent, double t);

/// A model set up for a maneuver: built, in its own static equilibrium, and rolling at the
/// initial speed with its wheel spins matched to it. Not copyable: the embedding refers to
/// the model it owns.
class VehicleRun {
 public:
  VehicleRun(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver, const SimulationOptions& options,
             const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {});
  VehicleRun(const VehicleRun&) = delete;
  VehicleRun& operator=(const VehicleRun&) = delete;

  /// One fixed step (not beyond `until`), or adaptive steps up to `until`; then the
  /// divergence checks. Throws SimulationError with the time and the state.
  void advance(double until);
  /// The output channels at the current state.
  std::vector<double> channels();
  /// Model 4: a message when a front wheel is outside its coefficient files' ranges.
  std::optional<std::string> rangeViolation() const;

  const IntegrationState& state() const { return state_; }
  const Embedding<double>& system() const { return system_; }
  const VehicleModel& vehicle() const { return vehicle_; }
  const StaticEquilibrium& equilibrium() const { return equilibrium_; }
  const IntegratorStatistics& statistics() const { return statistics_; }

 private:
  /// A core error (Newton, a singular B_d) as a SimulationError with the time and the state.
  SimulationError stopped(const std::runtime_error& e) const;

  Maneuver maneuver_;
  SimulationOptions options_;
  VehicleModel vehicle_;
  StaticEquilibrium equilibrium_;
  VehicleForces forces_;
  Embedding<double> system_;
  std::shared_ptr<SpeedHold> speed_hold_;
  IntegrationState state_;
  IntegratorStatistics statistics_;
  FixedStepMethod method_ = FixedStepMethod::RungeKutta4;
  long steps_ = 0;  // full fixed steps taken
  Eigen::VectorXd qdd_;
};

/// Runs `kind` built from `spec` through `maneuver`. Model 4 needs both front wheels'
/// steering functions.
SimulationResult simulate(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
                          const SimulationOptions& options,
                          const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {});

/// The result as CSV (one header line), written atomically.
std::string simulationCsv(const SimulationResult& result);
void writeSimulationCsv(const SimulationResult& result, const std::filesystem::path& path);

}  // namespace steercal::dynamics
