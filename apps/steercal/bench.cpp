// steercal bench: the paper's Fig. 4 table, measured. For each model, the compute time for
// 1 s of simulated time (the first second of the maneuver) with RK4 at 20 ms, explicit
// Euler at 7 ms and RK4 at 1 ms, and the time of one right-hand side; medians over repeats,
// with the machine named.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "steercal/bench_file.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/timing.hpp"
#include "steercal/dynamics/peer/simbody_model1.hpp"
#include "steercal/dynamics/vehicle/linear_model.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/output_files.hpp"
#include "steercal/set_vehicle_check.hpp"
#include "steercal/simulate_options.hpp"

namespace steercal::cli {
namespace {

struct BenchArguments {
  std::string vehicle, maneuver, coeffs, coeffs_4k, out;
  bool strict = false;
  std::vector<std::string> models;  // empty: every model the inputs allow
  int repeats = 5;
  bool peer = true;
};

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Scheme {
  const char* label;
  dynamics::IntegratorKind integrator;
  double dt;
};
constexpr Scheme kSchemes[] = {{"RK4 20 ms", dynamics::IntegratorKind::RungeKutta4, 0.02},
                               {"Euler 7 ms", dynamics::IntegratorKind::ExplicitEuler, 0.007},
                               {"RK4 1 ms", dynamics::IntegratorKind::RungeKutta4, 0.001}};

struct ModelTiming {
  std::string model;
  double rhs_us = 0.0;
  std::vector<double> seconds_per_simulated_second;  // by scheme
};

/// "1,2,3,4; 4 needs --coeffs", from the registry.
std::string modelListHelp() {
  std::vector<std::string> needing;
  for (const dynamics::VehicleModelEntry& entry : dynamics::vehicleModels())
    if (entry.needs_coefficients) needing.emplace_back(entry.name);
  return joinedNames(modelChoices(false), ",", ",") + "; " + joinedNames(needing, ", ", " and ") +
         (needing.size() == 1 ? " needs" : " need") + " --coeffs";
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArguments>();
  auto* command = app.add_subcommand(
      "bench", "Fig. 4: compute time per simulated second and per right-hand side, every model");
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command
      ->add_option("--maneuver", args->maneuver, "Maneuver file (YAML); its first second is timed")
      ->required();
  command->add_option("--coeffs", args->coeffs,
                      "Model 4's coefficient-file prefix (without it, Model 4 is skipped), and "
                      "Model 4k's when it has the wheel path's files");
  command->add_option("--coeffs-4k", args->coeffs_4k,
                      "Model 4k's own coefficient-file prefix, with the wheel path's files");
  command->add_option("--repeats", args->repeats, "Repeats per figure; medians are reported")
      ->check(CLI::Range(1, 1000));
  command->add_option("--out", args->out, "Directory for bench.json and bench.md");
  command
      ->add_option("--models", args->models,
                   "Only these multibody models (" + modelListHelp() + ")")
      ->delimiter(',')
      ->check(CLI::IsMember(modelChoices(false)));
  command->add_flag("!--no-peer", args->peer, "Skip the linear model and the Simbody peer");
  addStrictOption(*command, args->strict);
  command->callback([args] {
    if (!args->out.empty()) checkOutputDirectory("--out", args->out);
    const LoadedVehicle vehicle = loadVehicleFileWithDigest(args->vehicle);
    const VehicleSpec& spec = vehicle.spec;
    dynamics::Maneuver maneuver = dynamics::loadManeuverFile(args->maneuver);
    // --coeffs feeds Model 4, and Model 4k when it has the wheel path's files too; --coeffs-4k
    // gives Model 4k a set of its own.
    const std::string path_set = args->coeffs_4k.empty() ? args->coeffs : args->coeffs_4k;
    bool has_path = !path_set.empty();
    for (const auto& name : dynamics::wheelPathFileNames(path_set))
      has_path = has_path && std::filesystem::exists(name);
    auto available = [&](const dynamics::VehicleModelEntry& entry) {
      return !entry.needs_coefficients ||
             (entry.needs_wheel_path ? has_path || !args->coeffs_4k.empty()
                                     : !args->coeffs.empty());
    };
    std::vector<std::string> models;
    for (const dynamics::VehicleModelEntry& entry : dynamics::vehicleModels())
      if (available(entry)) models.emplace_back(entry.name);
    if (!args->models.empty()) {
      for (const std::string& model : args->models)
        if (const auto& entry = *dynamics::findVehicleModel(model); !available(entry))
          throw std::invalid_argument(
              "--models " + model + ": Model " + model +
              (entry.needs_wheel_path && !args->coeffs.empty()
                   ? " needs the wheel path's files PREFIX_wc_{x,y,z}_{left,right}.json, which "
                     "--coeffs " +
                         args->coeffs + " does not have; give them, or --coeffs-4k"
                   : " needs --coeffs, its coefficient-file prefix"));
      models = args->models;
    }
    // Each set is read only when a benched model reads it.
    auto benched = [&](bool wheel_path) {
      return std::any_of(models.begin(), models.end(), [&](const std::string& m) {
        const dynamics::VehicleModelEntry& entry = *dynamics::findVehicleModel(m);
        return entry.needs_coefficients && entry.needs_wheel_path == wheel_path;
      });
    };
    std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> steering, path;
    if (benched(false)) {
      steering = dynamics::loadSteeringFiles(args->coeffs);
      checkSetIsForVehicle("bench", args->coeffs, args->vehicle, vehicle, args->strict);
    }
    if (benched(true)) {
      path = dynamics::loadSteeringFiles(path_set, true);
      checkSetIsForVehicle("bench", path_set, args->vehicle, vehicle, args->strict);
    }
    std::vector<ModelTiming> timings;
    for (const std::string& model : models) {
      const dynamics::VehicleModelEntry& entry = *dynamics::findVehicleModel(model);
      const dynamics::VehicleModelKind kind = entry.kind;
      const auto& functions = entry.needs_wheel_path ? path : steering;
      ModelTiming timing{model, 0.0, {}};
      for (const Scheme& scheme : kSchemes) {
        dynamics::SimulationOptions options;
        options.integrator = scheme.integrator;
        options.dt = scheme.dt;
        timing.seconds_per_simulated_second.push_back(medianOf(args->repeats, [&] {
          dynamics::VehicleRun run(spec, kind, maneuver, options, functions);
          const auto start = std::chrono::steady_clock::now();
          while (run.state().t < 1.0 - 1e-12) run.advance(1.0);
          return seconds(start);
        }));
      }
      // One right-hand side as a simulation calls it: RK4 at 1 ms over the first second,
      // divided by its right-hand-side calls (the integrator's own work is negligible).
      {
        dynamics::SimulationOptions options;
        options.integrator = dynamics::IntegratorKind::RungeKutta4;
        options.dt = 0.001;
        long calls = 0;
        const double total = medianOf(args->repeats, [&] {
          dynamics::VehicleRun run(spec, kind, maneuver, options, functions);
          const auto start = std::chrono::steady_clock::now();
          while (run.state().t < 1.0 - 1e-12) run.advance(1.0);
          const double elapsed = seconds(start);
          calls = run.statistics().rhs_calls;
          return elapsed;
        });
        timing.rhs_us = 1e6 * total / static_cast<double>(calls);
      }
      timings.push_back(timing);
    }
    // The linear model, for scale.
    ModelTiming linear{"linear", 0.0, {}};
    for (const Scheme& scheme : kSchemes) {
      if (!args->peer) break;
      dynamics::SimulationOptions options;
      options.integrator = scheme.integrator;
      options.dt = scheme.dt;
      dynamics::Maneuver first = maneuver;
      first.duration = 1.0;
      linear.seconds_per_simulated_second.push_back(medianOf(args->repeats, [&] {
        const auto start = std::chrono::steady_clock::now();
        dynamics::simulateLinear(spec, first, options);
        return seconds(start);
      }));
    }

    // The peer, Simbody, on Model 1 in the same run: one forward-dynamics evaluation, and the
    // first second with its default Runge–Kutta–Merson at accuracy 1e-3 (it chooses its own
    // steps).
    double simbody_rhs_us = 0.0, simbody_second = 0.0;
    std::string simbody_note = "--no-peer";
    if (args->peer) try {
        dynamics::Maneuver first = maneuver;
        first.duration = 1.0;
        dynamics::SimbodyModel1 peer(spec, first);
        simbody_rhs_us = 1e6 * peer.secondsPerEvaluation(200 * args->repeats);
        simbody_second = medianOf(args->repeats, [&] {
          dynamics::SimbodyModel1 fresh(spec, first);
          const auto start = std::chrono::steady_clock::now();
          fresh.simulate(1e-3, 0.02);
          return seconds(start);
        });
      } catch (const std::invalid_argument& e) {
        simbody_note = e.what();
      }

    const std::string host = machineDescription();
    std::string md = "# steercal bench (paper Fig. 4)\n\nMachine: " + host + ". Medians of " +
                     std::to_string(args->repeats) + " repeats; the first second of `" +
                     maneuver.source + "`.\n\n" +
                     "| model | RK4 20 ms | Euler 7 ms | RK4 1 ms | one right-hand side | "
                     "real-time factor at RK4 20 ms |\n"
                     "|---|---|---|---|---|---|\n";
    BenchFile file{host, args->repeats, maneuver.source, {}, std::nullopt};
    auto addRow = [&](const ModelTiming& t) {
      md += "| " + t.model;
      for (double s : t.seconds_per_simulated_second) md += fmt::format(" | {:.3f} ms", 1e3 * s);
      md += t.rhs_us > 0.0 ? fmt::format(" | {:.2f} µs", t.rhs_us) : std::string(" | —");
      md += fmt::format(" | {:.0f}× |\n", 1.0 / t.seconds_per_simulated_second[0]);
      const std::vector<double>& per_scheme = t.seconds_per_simulated_second;  // kSchemes order
      file.models.push_back({t.model, t.rhs_us, {per_scheme[0], per_scheme[1], per_scheme[2]}});
    };
    for (const ModelTiming& t : timings) addRow(t);
    if (args->peer) addRow(linear);
    const bool model1 =
        timings.front().model == dynamics::vehicleModelName(dynamics::VehicleModelKind::Model1);
    if (simbody_rhs_us > 0.0 && model1) {
      md += fmt::format(
          "| Simbody, Model 1 (RK–Merson, accuracy 1e-3) | {:.3f} ms | — | — | {:.2f} µs | {:.0f}× "
          "|\n",
          1e3 * simbody_second, simbody_rhs_us, 1.0 / simbody_second);
      md += fmt::format(
          "\nSimbody against our Model 1: {:.1f}× the time per right-hand side, {:.1f}× the time "
          "per simulated second "
          "(ours at RK4 20 ms).\n",
          simbody_rhs_us / timings[0].rhs_us,
          simbody_second / timings[0].seconds_per_simulated_second[0]);
      file.simbody_model1 = BenchPeerRecord{simbody_rhs_us, simbody_second};
    } else {
      md += "\nSimbody not run: " + (model1 ? simbody_note : std::string("Model 1 not benched")) +
            "\n";
    }
    if (model1) {
      md += fmt::format("\nRatios to Model 1 at RK4 20 ms:");
      for (const ModelTiming& t : timings)
        md += fmt::format(
            " Model {} {:.2f};", t.model.c_str(),
            t.seconds_per_simulated_second[0] / timings[0].seconds_per_simulated_second[0]);
      md += fmt::format(
          "\nEuler 7 ms against RK4 20 ms, Model 1: {:.2f}.\n",
          timings[0].seconds_per_simulated_second[1] / timings[0].seconds_per_simulated_second[0]);
    }
    const auto timed = [&](dynamics::VehicleModelKind kind) {
      const std::string name = dynamics::vehicleModelName(kind);
      const auto t = std::find_if(timings.begin(), timings.end(),
                                  [&](const ModelTiming& m) { return m.model == name; });
      return t == timings.end() ? 0.0 : t->rhs_us;
    };
    const double rhs4 = timed(dynamics::VehicleModelKind::Model4),
                 rhs4k = timed(dynamics::VehicleModelKind::Model4k);
    if (rhs4 > 0.0 && rhs4k > 0.0)
      md += fmt::format("\nModel 4k against Model 4, one right-hand side: {:.2f}.\n", rhs4k / rhs4);
    std::fputs(md.c_str(), stdout);
    if (!args->out.empty()) {
      std::filesystem::create_directories(args->out);
      OutputFileSet outputs;  // both files or neither
      outputs.add(std::filesystem::path(args->out) / kBenchMarkdown) << md;
      outputs.add(std::filesystem::path(args->out) / kBenchJson)
          << nlohmann::json(file).dump(2) << "\n";
      outputs.commit();
    }
  });
}

}  // namespace steercal::cli
