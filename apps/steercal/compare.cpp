// steercal compare: several models through one maneuver against a reference model: RMS and
// peak error per channel (Markdown and JSON) and the paper's Fig. 2 and Fig. 3 plots.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "report/report_files.hpp"
#include "steercal/calibration/comparison_file.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/worker_pool.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/output_files.hpp"
#include "steercal/set_vehicle_check.hpp"
#include "steercal/simulate_options.hpp"

namespace steercal::cli {
namespace {

struct CompareArguments {
  std::string vehicle, maneuver, out, reference = "1";
  std::vector<std::string> models = modelChoices(true);
  std::vector<std::string> variants;
  ModelArguments model;
};

/// --variant NAME=MODEL:PREFIX: one more run, of MODEL with the coefficient set PREFIX, named
/// NAME in the files, the tables and the figure (the pipeline's Fig. 3 shows Model 4 with its
/// fitted and its tuned set, and Model 4k with its own).
struct Variant {
  std::string name, model, coeffs;
};

Variant parseVariant(const std::string& text) {
  const auto fail = [&](const std::string& rule) -> Variant {
    throw CommandError("--variant '" + text + "': " + rule);
  };
  const auto equals = text.find('='), colon = text.find(':', equals + 1);
  if (equals == std::string::npos || colon == std::string::npos)
    return fail("expected NAME=MODEL:PREFIX, e.g. 4-tuned=4:out/coefficients/eq20_tuned");
  Variant v{text.substr(0, equals), text.substr(equals + 1, colon - equals - 1),
            text.substr(colon + 1)};
  if (v.name.empty() || v.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUV"
                                                 "WXYZ0123456789_-.") != std::string::npos)
    return fail("NAME '" + v.name + "' must be letters, digits, '_', '-' or '.' (it names run_" +
                "NAME.csv)");
  const std::vector<std::string> names = modelChoices(true);
  if (std::find(names.begin(), names.end(), v.name) != names.end() && v.name != v.model)
    return fail("NAME '" + v.name + "' is another model's name; choose another");
  const dynamics::VehicleModelEntry* entry = dynamics::findVehicleModel(v.model);
  if (!entry || !entry->needs_coefficients)
    return fail("MODEL '" + v.model + "': expected a model that reads a coefficient set");
  if (v.coeffs.empty()) return fail("PREFIX is empty: " + coefficientSetText(*entry));
  return v;
}

struct Panel {
  const char* channel;
  const char* label;
};
constexpr Panel kPanels[] = {{"ay_mps2", "lateral acceleration [m/s^2]"},
                             {"yaw_rate_radps", "yaw rate [rad/s]"},
                             {"roll_rate_radps", "roll velocity [rad/s]"},
                             {"steering_wheel_torque_nm", "steering-wheel torque [N m]"}};

/// Stacked panels against time, one curve per model: the paper's Fig. 2 and Fig. 3 layout,
/// and below them the torque the driver feels.
/// The figure is rendered from the run CSVs already in `files`.
void plotFigure(report::ReportFiles& files, const std::string& stem, const std::string& title,
                const std::vector<std::string>& models) {
  std::ostringstream gp;
  gp << "set terminal svg size 900," << 300 * std::size(kPanels)
     << " font 'sans,11' noenhanced\nset output '" << stem << ".svg'\n"
     << "set datafile separator ','\nset key top right\nset grid\nset multiplot layout "
     << std::size(kPanels) << ",1 title '" << title << "'\n";
  for (const Panel& panel : kPanels) {
    gp << "set ylabel '" << panel.label << "'\nset xlabel 'time [s]'\nplot ";
    for (std::size_t k = 0; k < models.size(); ++k)
      gp << (k ? ", " : "") << "'run_" << models[k] << ".csv' using 't_s':'" << panel.channel
         << "' with lines lw 1.5 title '"
         << (models[k] == "linear" ? std::string("linear") : "Model " + models[k]) << "'";
    gp << "\n";
  }
  gp << "unset multiplot\n";
  files.add(stem + ".gp", gp.str());
  files.render(stem + ".gp");
}

std::string modelLabel(const std::string& model) {
  return model == "linear" ? "linear" : "Model " + model;
}

}  // namespace

void addCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArguments>();
  auto* command = app.add_subcommand(
      "compare",
      "Run several models through a maneuver and compare them with a reference (Fig. 2, Fig. 3)");
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command->add_option("--maneuver", args->maneuver, "Maneuver file (YAML)")->required();
  command
      ->add_option("--models", args->models,
                   "Comma-separated: " + joinedNames(modelChoices(true), ", ", ", "))
      ->delimiter(',')
      ->check(CLI::IsMember(modelChoices(true)));
  command->add_option("--reference", args->reference, "The model the others are measured against")
      ->check(CLI::IsMember(modelChoices(true)));
  command
      ->add_option("--out", args->out,
                   "Output directory: run_<model>.csv, comparison.md/.json, fig2.svg, fig3.svg")
      ->required();
  command->add_option(
      "--variant", args->variants,
      "NAME=MODEL:PREFIX: also run MODEL with the set PREFIX, as NAME (repeatable)");
  addModelOptions(*command, args->model);
  command->callback([args] {
    checkOutputDirectory("--out", args->out);
    const LoadedVehicle vehicle = loadVehicleFileWithDigest(args->vehicle);
    const VehicleSpec& spec = vehicle.spec;
    const dynamics::Maneuver maneuver = dynamics::loadManeuverFile(args->maneuver);
    if (!args->model.coeffs.empty())
      checkSetIsForVehicle("compare", args->model.coeffs, args->vehicle, vehicle,
                           args->model.strict);
    std::vector<std::string> models = args->models;
    for (const std::string& model : models)
      if (const auto* entry = dynamics::findVehicleModel(model);
          entry && entry->needs_coefficients && args->model.coeffs.empty())
        throw CommandError(
            "Model " + model +
            " is among --models but --coeffs PREFIX is not given (its steering and camber "
            "functions PREFIX_{delta,gamma}_{left,right}.json); give it, or leave " +
            model + " out of --models");
    if (std::find(models.begin(), models.end(), args->reference) == models.end())
      models.insert(models.begin(), args->reference);
    std::vector<Variant> variants;
    for (const std::string& text : args->variants) {
      variants.push_back(parseVariant(text));
      const std::string& name = variants.back().name;
      const bool repeated = std::any_of(variants.begin(), variants.end() - 1,
                                        [&](const Variant& v) { return v.name == name; });
      if (repeated || std::find(models.begin(), models.end(), name) != models.end())
        throw CommandError("--variant '" + text + "': NAME '" + name + "' is " +
                           (repeated ? "given twice" : "also a run of --models"));
      checkSetIsForVehicle("compare", variants.back().coeffs, args->vehicle, vehicle,
                           args->model.strict);
    }
    ModelArguments options = args->model;
    // A common grid for the error measures: the whole number of steps nearest 0.01 s.
    if (options.output_dt == 0.0)
      options.output_dt = options.dt * std::max(1.0, std::round(0.01 / options.dt));
    // The runs are independent: in parallel, each model once in the order of their names, then
    // the variants.
    const std::set<std::string> distinct(models.begin(), models.end());
    std::vector<Variant> order;
    for (const std::string& m : distinct) order.push_back({m, m, options.coeffs});
    order.insert(order.end(), variants.begin(), variants.end());
    std::vector<dynamics::SimulationResult> results = parallelMap(order.size(), [&](std::size_t k) {
      ModelArguments run_options = options;
      run_options.coeffs = order[k].coeffs;
      return runModel(spec, maneuver, order[k].model, run_options);
    });
    std::map<std::string, dynamics::SimulationResult> runs;
    for (std::size_t k = 0; k < order.size(); ++k)
      runs.emplace(order[k].name, std::move(results[k]));

    const std::filesystem::path dir = args->out;
    std::filesystem::create_directories(dir);
    const calibration::Comparison comparison = calibration::compareRuns(runs, args->reference);
    const nlohmann::json json = calibration::comparisonFile(comparison, maneuver);
    // Every run's CSV, the comparison and the figures, or none of them.
    report::ReportFiles files(dir);
    for (const auto& [model, result] : runs)
      files.add("run_" + model + ".csv", dynamics::simulationCsv(result));
    files.add(kComparisonMarkdown, calibration::comparisonMarkdown(comparison, maneuver.name));
    files.add(kComparisonJson, json.dump(2) + "\n");

    // Fig. 2: the reference against the linear model; Fig. 3: the multibody models.
    std::vector<std::string> fig2{args->reference}, fig3;
    if (runs.count("linear") && args->reference != "linear") fig2.push_back("linear");
    for (const std::string& m : dynamics::vehicleModelNames())
      if (distinct.count(m)) fig3.push_back(m);
    for (const Variant& v : variants) fig3.push_back(v.name);
    if (fig2.size() > 1)
      plotFigure(files, kFig2,
                 modelLabel(args->reference) + " and the linear model: " + maneuver.name, fig2);
    if (fig3.size() > 1)
      plotFigure(
          files, kFig3,
          "Models " +
              [&] {
                std::string list;
                for (const auto& m : fig3) list += (list.empty() ? "" : ", ") + m;
                return list;
              }() +
              ": " + maneuver.name,
          fig3);
    OutputFileSet outputs;
    files.addTo(outputs);
    outputs.commit();
    std::fputs(calibration::comparisonMarkdown(comparison, maneuver.name).c_str(), stdout);
    for (const auto& [model, result] : runs)
      printWarnings("steercal compare: warning (" + modelLabel(model) + "): ", result);
    fmt::print("wrote {}\n", dir.string().c_str());
  });
}

}  // namespace steercal::cli
