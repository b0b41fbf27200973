#pragma once
// A vehicle model run through a maneuver (docs/vehicle-models.md, docs/reference-car.md): static
// setup, the initial speed with the wheel spins matched to it, integration, and the output channels
// of paper Fig. 2–3. Errors stop the run with the time and the state: Newton failing on the
// constraints, a diverging state, or (by option) Model 4 leaving its coefficient files'
// validity ranges.
//
// The channels are those of channels.hpp's table.

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "steercal/dynamics/mbs/integrators.hpp"
#include "steercal/dynamics/vehicle/channels.hpp"
#include "steercal/dynamics/vehicle/course.hpp"
#include "steercal/dynamics/vehicle/driver_inputs.hpp"
#include "steercal/dynamics/vehicle/maneuver.hpp"
#include "steercal/dynamics/vehicle/path_driver.hpp"
#include "steercal/dynamics/vehicle/powertrain_law.hpp"
#include "steercal/dynamics/vehicle/static_equilibrium.hpp"
#include "steercal/kinematics/corner_geometry.hpp"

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
  double dt = 1e-3;              // s, fixed steps; the adaptive method's first step
  double output_interval = 0.0;  // s; 0: every step (fixed), 0.01 s (adaptive)
  LongitudinalMode longitudinal = LongitudinalMode::Rolling;
  RangePolicy range_policy = RangePolicy::Warn;
  AdaptiveOptions adaptive{1e-8, 1e-10, 1e-3, 1e-12, 0.02};
  // Work limits (docs/reliability.md): a run is estimated before it starts and refused above
  // them; an adaptive run, whose steps are not known in advance, stops on reaching max_steps.
  double max_steps = 1e8;  // about 20 min of Model 1 at 10 µs per right-hand side
  double max_rows = 2e6;   // about 0.8 GB of CSV, or of memory when the rows are kept
};

/// Receives each output row as it is made. A run given one keeps no rows, so its memory
/// stays flat however long it runs.
using RowSink = std::function<void(const std::vector<double>& row)>;
/// Receives the driver inputs each step applied (`simulate --record-inputs`), and at the end
/// those at the end time.
using InputSink = std::function<void(const AppliedInputs& applied)>;

/// The work of a run, estimated before it starts.
struct SimulationWork {
  double steps = 0.0;  // fixed-step runs; 0 when adaptive (not known in advance)
  double rows = 0.0;
};
SimulationWork estimateSimulationWork(const Maneuver& maneuver, const SimulationOptions& options);
/// Throws std::invalid_argument when the estimate is above the options' limits, with the
/// estimate, the limit and how to raise it, or when a sine steer is at or above the step's
/// Nyquist frequency (the steps would sample an alias of it).
void checkSimulationWork(const Maneuver& maneuver, const SimulationOptions& options);
/// Throws std::invalid_argument when the maneuver moves the rack beyond the vehicle's travel,
/// naming the maneuver's key and the vehicle's, steers by torque a vehicle without the
/// steering column and rack end stops that torque mode needs, or has a course for a vehicle
/// without the outline its lanes are checked on.
void checkManeuverFitsVehicle(const Maneuver& maneuver, const VehicleSpec& spec);
/// A warning when the output rows sample a sine steer below its Nyquist rate (the run is
/// right, its CSV shows an alias).
std::optional<std::string> outputAliasingWarning(const Maneuver& maneuver,
                                                 const SimulationOptions& options);

/// Throws std::invalid_argument unless the step is positive and finite and, for the fixed
/// steps, the output interval (when set) is a whole number of steps: the output rows of a
/// fixed-step run fall on steps, so any other interval would space them unevenly.
void checkSimulationOptions(const SimulationOptions& options);

struct SimulationResult {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  StaticEquilibrium equilibrium;
  IntegratorStatistics statistics;
  std::vector<std::string> warnings;  // the first kMaxKeptWarnings
  long warning_count = 0;             // all of them
  static constexpr std::size_t kMaxKeptWarnings = 20;
  /// With a course, how the car went through its lanes (checked at every step).
  std::optional<CourseResult> course;
  std::string course_name;
  /// The values of one column; throws std::out_of_range for an unknown name.
  std::vector<double> column(const std::string& name) const;
};

class SimulationError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One output row of a model at the system's last evaluation (with its q̈_i and inputs).
std::vector<double> vehicleChannels(const VehicleModel& vehicle, const VehicleForces& forces,
                                    const Embedding<double>& system,
                                    const Eigen::VectorXd& qdd_independent, double t,
                                    const EvaluationInputs& inputs);
/// The buffers of vehicleChannelSample; after a call, `qdd` holds all of q̈.
struct ChannelWorkspace {
  Eigen::VectorXd qdd, lambda;
  MultiplierWorkspace<double> multipliers;
};
/// The same into a sample, allocating nothing once the workspace is sized (a live run).
void vehicleChannelSample(const VehicleModel& vehicle, const VehicleForces& forces,
                          const Embedding<double>& system, const Eigen::VectorXd& qdd_independent,
                          double t, const EvaluationInputs& inputs, ChannelWorkspace& workspace,
                          ChannelSample& sample);
/// A body point's acceleration, ground axes, at the last evaluation's motion and all of q̈;
/// `motion` gets the point's position, velocity and bias (without the partials).
Vec3 pointAcceleration(const std::vector<BodyMotion<double>>& bodies, const BodyPoint& point,
                       const Eigen::VectorXd& qdd, PointMotion<double>& motion);

/// One step's live driver inputs (Maneuver::live), sampled at the step's start.
struct LiveControls {
  double steering = 0.0;               // in the maneuver's steering input's SI unit
  double throttle = 0.0, brake = 0.0;  // 0–1; applied when the maneuver has the pedal
  std::optional<int> gear;             // 1 first, 0 neutral, -1 reverse; none: the selector's
};

/// A vehicle model built for a maneuver, to be shared (read only) by any number of runs,
/// also on several threads. Its rack follows `maneuver`, which must outlive it. Throws
/// std::invalid_argument first when the maneuver does not fit the vehicle
/// (checkManeuverFitsVehicle).
std::shared_ptr<const VehicleModel> buildVehicleForManeuver(
    const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {});

/// A model set up for a maneuver: built, in its own static equilibrium, and rolling at the
/// initial speed with its wheel spins matched to it. The vehicle model is constant and may
/// be shared; everything the run changes is its own: the embedding's data, the state
/// (q_i, q̇_i and the speed hold's integral z), the inputs u and the integrator's
/// workspace. Not copyable: the embedding and the inputs' views refer to its members.
class VehicleRun {
 public:
  VehicleRun(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
             const SimulationOptions& options,
             const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {});
  /// On a shared model built for the same maneuver (buildVehicleForManeuver).
  VehicleRun(std::shared_ptr<const VehicleModel> vehicle, const VehicleSpec& spec,
             const Maneuver& maneuver, const SimulationOptions& options);
  VehicleRun(const VehicleRun&) = delete;
  VehicleRun& operator=(const VehicleRun&) = delete;

  /// One fixed step (not beyond `until`), or adaptive steps up to `until`; then the
  /// divergence checks. Throws SimulationError with the time and the state.
  void advance(double until);
  /// The output channels at the current state.
  std::vector<double> channels();
  /// Evaluates the model at the current state, as channels() does first; then system()
  /// holds that evaluation and qddIndependent() its independent accelerations.
  void evaluateAtState();
  const Eigen::VectorXd& qddIndependent() const { return qdd_; }
  const VehicleForces& forces() const { return forces_; }
  /// A live run's inputs for the next advance() (docs/realtime.md, "Timing"): the steering
  /// reaches `controls.steering` two steps on, by straight lines; the pedals and the gear
  /// hold over the step. Throws std::logic_error when the maneuver is not live.
  void setLiveControls(const LiveControls& controls);
  /// A live run's last sample, at the end of the step after the current time, with the
  /// current pedals and gear: a record's last row, without which the last step's end could
  /// not be replayed (live_steering.hpp).
  AppliedInputs liveSteeringAhead() const;
  /// Eigenvalues of the equations linearised about the current state, ẋ = f(x) in
  /// x = (q_i, q̇_i, the force elements' first-order states), from central differences of
  /// the right-hand side; the step check reads them (step_stability.hpp). Costs
  /// 2·(2·n_i + n_x) right-hand sides.
  Eigen::VectorXcd linearizedEigenvalues();
  /// Model 4: a message when a front wheel is outside its coefficient files' ranges, or the
  /// speed outside a C_r(V) correction's fitted speeds (SteeringFunction::covers).
  std::optional<std::string> rangeViolation() const;
  /// The same as numbers, allocating nothing (a live run's count of them).
  struct RangeViolation {
    double t = 0.0;
    Side side = Side::Left;
    double z = 0.0, rack = 0.0, roll = 0.0, speed = 0.0;
    std::string text() const;
  };
  std::optional<RangeViolation> findRangeViolation() const;

  const IntegrationState& state() const { return state_; }
  const Embedding<double>& system() const { return system_; }
  const VehicleModel& vehicle() const { return *vehicle_; }
  /// The inputs u and auxiliary states z the next evaluation at the current state reads.
  EvaluationInputs inputs() const;
  const StaticEquilibrium& equilibrium() const { return equilibrium_; }
  const IntegratorStatistics& statistics() const { return statistics_; }
  /// The decay rates, 1/s, of the pedals' stiffest modes, which the initial state may not
  /// show: each braked wheel's smoothed brake at standstill (b = 1), and the engaged clutch
  /// between the engine and freely turning driven wheels. The step check adds them.
  std::vector<double> pedalModeRates() const;
  /// The driver inputs the last step applied, from its start; before any step, those of the
  /// first.
  const AppliedInputs& applied() const { return applied_; }
  /// The driver inputs the maneuver gives at t, in the current gear; with the closed-loop
  /// driver, those of its last sample, and its rack at t.
  AppliedInputs appliedAt(double t) const;
  /// The maneuver's course for this vehicle, if it has one, with how the run has gone
  /// through it so far (checked after every step).
  const std::optional<CourseMonitor>& course() const { return course_; }
  /// The chassis frame's origin in the ground frame and its yaw, from the state.
  struct PlanarPose {
    double x = 0.0, y = 0.0, yaw = 0.0;
  };
  PlanarPose planarPose() const;
  /// The closed-loop driver's state (its path position, rack segment, pedals).
  const DriverState& driverState() const { return driver_state_; }

 private:
  /// The forces, the initial state and the first evaluation, after the members are built.
  void setUp(const VehicleSpec& spec);
  /// A core error (Newton, a singular B_d) as a SimulationError with the time and the state,
  /// and, when a front corner is at the edge of its linkage's reach, which and why.
  SimulationError stopped(const std::runtime_error& e) const;
  /// The first front corner whose linkage cannot be assembled at the state, or at the state
  /// a step ahead at its rates: what, where, and the likely cause.
  std::optional<std::string> cornerBeyondReach() const;

  /// With a throttle, the powertrain: its checks, the engine's state and the first gear.
  void setUpPowertrain(const VehicleSpec& spec);
  /// The gear for the next step: the selector's, the manual table's, or the schedule's.
  int nextGear() const;
  /// The driven wheels' mean spin, rad/s.
  double drivenSpin() const;
  /// With a driver: its law, from the maneuver's path or the course's centreline and the
  /// car's linear model.
  void setUpDriver(const VehicleSpec& spec);
  /// What the driver sees, from the state.
  DriverObservation observation() const;
  /// The driver's rack segment into the inputs u, which the rack's drive reads.
  void holdDriverRack();
  /// The pedals at t: the driver's last sample's, or the maneuver's.
  double throttleAt(double t) const;
  double brakeAt(double t) const;

  Maneuver maneuver_;
  SimulationOptions options_;
  std::shared_ptr<const VehicleModel> vehicle_;
  StaticEquilibrium equilibrium_;
  VehicleForces forces_;
  Embedding<double> system_;
  IntegrationState state_;
  // u: the speed for C_r(V), held over each step; ż: the speed hold's, if any.
  std::array<double, kVehicleInputCount> u_{};
  // The gearbox, a sampled controller's state: the engaged gear and when it last shifted.
  std::optional<PowertrainLaw> powertrain_;
  int gear_ = 0;
  double last_shift_ = -1e300;
  AppliedInputs applied_;
  std::array<double, 4> brake_torques_{};  // N·m at full brake, by WheelPosition
  std::optional<CourseMonitor> course_;
  /// The state's pose to the course's monitor.
  void observeCourse();
  LiveControls live_;
  /// A live run's samples in u for the next step: those at its start and end carried on,
  /// the new one at the end of the step after (live_steering.hpp).
  void shiftLiveSteering();
  std::optional<PathDriver> driver_;
  DriverState driver_state_;  // a sampled controller's state, as the gearbox's
  /// Sets the inputs u of the step from the current state: speed, pedals, gear.
  void applyInputs();
  IntegratorInputs integrator_inputs_;
  StepWorkspace workspace_;
  IntegratorStatistics statistics_;
  FixedStepMethod method_ = FixedStepMethod::RungeKutta4;
  long steps_ = 0;  // full fixed steps taken
  Eigen::VectorXd qdd_;
  // For cornerBeyondReach: the front corners' linkages, the LCA's range and the stops.
  std::array<CornerGeometry, 2> corners_;
  double lca_rotation_range_ = 0.0;
  SuspensionStopsSpec front_stops_;
};

/// Throws std::invalid_argument when the run's fixed step is beyond the explicit method's
/// stability limit for the model's decaying modes at its initial state (step_stability.hpp).
/// simulate() checks every run; a live run calls it once before its first step.
void checkStableStep(VehicleRun& run, const SimulationOptions& options);

/// Runs `kind` built from `spec` through `maneuver`. Model 4 needs both front wheels'
/// steering functions.
/// With a `sink`, the rows go to it and the result holds none.
SimulationResult simulate(
    const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
    const SimulationOptions& options,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {},
    const RowSink& sink = {}, const InputSink& inputs = {});
/// The same on a shared model built for `maneuver` (buildVehicleForManeuver); runs on one
/// model may go on side by side on several threads.
SimulationResult simulate(std::shared_ptr<const VehicleModel> vehicle, const VehicleSpec& spec,
                          const Maneuver& maneuver, const SimulationOptions& options,
                          const RowSink& sink = {}, const InputSink& inputs = {});

/// The result as CSV (one header line), written atomically.
std::string simulationCsv(const SimulationResult& result);
/// The CSV's header line and one row's line, each with its newline, for a streamed run.
std::string simulationCsvHeader(const std::vector<std::string>& columns);
std::string simulationCsvRow(const std::vector<double>& row);
void writeSimulationCsv(const SimulationResult& result, const std::filesystem::path& path);

}  // namespace steercal::dynamics
