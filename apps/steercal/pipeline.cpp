// steercal pipeline: the project's main job (docs/architecture.md#the-pipeline, issue 6). From a
// vehicle file to a tuned real-time model: check, sweep, the eq. 19 and eq. 20 fits, C_r(V),
// tuning, validation runs, the Fig. 4 timing table and report.html. Every stage is one steercal
// subcommand, run in this process, so the report can name the command behind each number.
// A stage whose command, input files and program are unchanged since it last completed, and
// whose outputs are the ones it wrote, is skipped (keyed on SHA-256 of the files' contents
// and of the steercal executable, in DIR/pipeline.json); its outputs are written
// atomically, and the state after each stage, so an interrupted run resumes where it stopped.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "report/pipeline_report.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/directory_lock.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/common/version.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/output_files.hpp"
#include "steercal/pipeline_state.hpp"

namespace steercal::cli {
namespace {

namespace fs = std::filesystem;

struct PipelineArguments {
  std::string vehicle, out;
  std::string maneuver = std::string(kDataDirectory) + "/maneuvers/step-steer-100kph.yaml";
  std::vector<std::string> train{std::string(kDataDirectory) + "/maneuvers/step-steer-100kph.yaml",
                                 std::string(kDataDirectory) + "/maneuvers/ramp-steer-100kph.yaml"};
  std::vector<std::string> holdout{std::string(kDataDirectory) +
                                   "/maneuvers/sine-steer-80kph.yaml"};
  std::string height = "-80mm:80mm:21", roll = "-6deg:6deg:11";
  int evaluations = 120, bench_repeats = 3;
  std::string max_rows;  // the sweep's --max-rows, passed on when given
  bool force = false, no_bench = false;
};

struct Stage {
  std::string name, purpose;
  std::vector<std::string> args;  // the subcommand, without the program name
  std::vector<fs::path> inputs;   // files whose contents key the stage (besides its command)
  std::vector<fs::path> outputs;  // what it must leave behind
  bool always = false;            // run every time (cheap, and the first line of defence)
};

std::string commandLine(const std::vector<std::string>& args) {
  std::string line = "steercal";
  for (const std::string& a : args)
    line += " " + (a.find(' ') == std::string::npos ? a : "'" + a + "'");
  return line;
}

/// What the program itself contributes to every key: its version and the SHA-256 of its own
/// executable, so that a rebuilt steercal (a changed method) reruns every stage.
const std::string& programKey() {
  static const std::string key = [] {
    std::string k = kToolVersion;
    std::error_code error;
    const fs::path self = fs::read_symlink("/proc/self/exe", error);
    if (!error) k += " " + sha256OfFile(self);
    return k;
  }();
  return key;
}

std::string stageKey(const Stage& stage) {
  std::string material = commandLine(stage.args) + "\n" + programKey() + "\n";
  for (const fs::path& input : stage.inputs)
    material += input.string() + " " + sha256OfFile(input) + "\n";
  return sha256OfBytes(material);
}

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ",") + item;
  return text;
}

std::vector<Stage> pipelineStages(const PipelineArguments& a, const fs::path& vehicle,
                                  const VehicleSpec& spec, const PipelineFiles& f) {
  const std::string v = vehicle.string();
  const fs::path maneuver = fs::absolute(a.maneuver);
  std::vector<fs::path> train_files, holdout_files;
  std::vector<std::string> train, holdout;
  for (const auto& t : a.train)
    train_files.push_back(fs::absolute(t)), train.push_back(fs::absolute(t).string());
  for (const auto& h : a.holdout)
    holdout_files.push_back(fs::absolute(h)), holdout.push_back(fs::absolute(h).string());
  auto plus = [](std::vector<fs::path> x, const std::vector<fs::path>& y) {
    x.insert(x.end(), y.begin(), y.end());
    return x;
  };
  std::vector<Stage> stages;
  stages.push_back({"check",
                    "the vehicle file parses, validates and assembles at design",
                    {"check", "--vehicle", v},
                    {vehicle},
                    {},
                    true});
  const std::string rack =
      fmt::format("--rack={:.6g}mm:{:.6g}mm:41", -1e3 * spec.steering.rack_travel,
                  1e3 * spec.steering.rack_travel);
  std::vector<std::string> sweep = {"sweep",
                                    "--vehicle",
                                    v,
                                    rack,
                                    "--height=" + a.height,
                                    "--roll=" + a.roll,
                                    "--out",
                                    f.sweep_csv.string(),
                                    "--report",
                                    f.sweep_report.string(),
                                    "--quiet"};
  // Only when given, so that a run without it keeps its stage's key (and resumes).
  if (!a.max_rows.empty()) sweep.insert(sweep.end(), {"--max-rows", a.max_rows});
  stages.push_back({"sweep",
                    "the kinematic sweep over the whole rack travel",
                    std::move(sweep),
                    {vehicle},
                    {f.sweep_csv, f.sweep_json}});
  for (const char* form : {"eq19", "eq20"})
    for (const char* target : {"delta", "gamma"}) {
      const fs::path out = f.coefficients / (std::string(form) + "_" + target + ".json");
      std::vector<fs::path> files;
      for (const char* side : {"left", "right"})
        files.push_back(f.coefficients / (std::string(form) + "_" + target + "_" + side + ".json"));
      stages.push_back(
          {std::string("fit-") + form + "-" + target,
           std::string("the ") + form + " fit of " + target + ", both wheels",
           {"fit", "--sweep", f.sweep_csv.string(), "--form", form, "--target", target, "--side",
            "both", "--frame", "road", "--out", out.string(), "--report", f.fit_report.string()},
           {f.sweep_csv, f.sweep_json},
           files});
    }
  // Model 4k's set: chassis-frame δ and γ and the wheel centre, as cubic B-splines of (z, r)
  // over the whole sweep (docs/fit.md, "bspline").
  for (const char* target : {"delta", "gamma", "wc_x", "wc_y", "wc_z"}) {
    const fs::path out = f.coefficients / (std::string("4k_") + target + ".json");
    std::vector<fs::path> files;
    for (const char* side : {"left", "right"})
      files.push_back(f.coefficients / (std::string("4k_") + target + "_" + side + ".json"));
    stages.push_back(
        {std::string("fit-4k-") + target,
         std::string("Model 4k's bspline fit of ") + target + ", chassis frame",
         {"fit", "--sweep", f.sweep_csv.string(), "--form", "bspline", "--target", target, "--side",
          "both", "--out", out.string(), "--report", f.fit_report.string()},
         {f.sweep_csv, f.sweep_json},
         files});
  }
  stages.push_back(
      {"crv",
       "C_r(V) of eq. 19 from Model 1 and Model 4 runs at six speeds",
       {"crv", "--vehicle", v, "--coeffs", f.coefficientPrefix("eq19").string(), "--maneuver",
        maneuver.string(), "--out", f.coefficientPrefix("eq19_crv").string(), "--report",
        f.calibration.string()},
       plus({vehicle, maneuver}, coefficientFiles(f.coefficientPrefix("eq19"))),
       plus({f.crv_json, f.crv_md}, coefficientFiles(f.coefficientPrefix("eq19_crv")))});
  std::vector<std::string> tune{"tune",
                                "--vehicle",
                                v,
                                "--coeffs",
                                f.coefficientPrefix("eq20").string(),
                                "--train",
                                joined(train),
                                "--evaluations",
                                std::to_string(a.evaluations),
                                "--free-cr",
                                "--free-roll-stiffness",
                                "--out",
                                f.coefficientPrefix("eq20_tuned").string(),
                                "--report",
                                f.calibration.string()};
  if (!holdout.empty()) tune.insert(tune.end(), {"--holdout", joined(holdout)});
  stages.push_back({"tune",
                    "NLopt tuning of eq. 20's roll terms, C_r and the front anti-roll bar against "
                    "Model 1, ay and yaw rate no worse",
                    tune,
                    plus(plus({vehicle}, coefficientFiles(f.coefficientPrefix("eq20"))),
                         plus(train_files, holdout_files)),
                    plus({f.tuning_json, f.tuning_md, f.tuning_log},
                         coefficientFiles(f.coefficientPrefix("eq20_tuned")))});
  for (const auto& [name, prefix, models] : {std::tuple{"untuned", "eq20", "1,2,3,4,linear"},
                                             {"tuned", "eq20_tuned", "1,4"},
                                             {"eq19_crv", "eq19_crv", "1,4"}}) {
    const ValidationFiles out = f.validation(name);
    std::vector<fs::path> outputs{out.comparison_json, out.fig3_svg};
    if (std::string(models).find("linear") != std::string::npos) outputs.push_back(out.fig2_svg);
    stages.push_back(
        {std::string("validate-") + name,
         std::string("the reference maneuver, Model 4 with ") + prefix + " against Model 1",
         {"compare", "--vehicle", v, "--maneuver", maneuver.string(), "--models", models,
          "--reference", "1", "--coeffs", f.coefficientPrefix(prefix).string(), "--dt", "0.005",
          "--out", out.dir.string()},
         plus({vehicle, maneuver}, coefficientFiles(f.coefficientPrefix(prefix))),
         outputs});
  }
  // Fig. 3 of the pipeline: Model 1 against the paper's Model 4, fitted and tuned, and Model
  // 4k, on the reference maneuver and on each training and held-out one.
  std::vector<fs::path> validated{maneuver};
  for (const fs::path& m : plus(train_files, holdout_files))
    if (std::find(validated.begin(), validated.end(), m) == validated.end()) validated.push_back(m);
  const std::vector<fs::path> sets = plus(
      plus(coefficientFiles(f.coefficientPrefix("eq20")),
           coefficientFiles(f.coefficientPrefix("eq20_tuned"))),
      plus(coefficientFiles(f.coefficientPrefix("4k")), wheelPathFiles(f.coefficientPrefix("4k"))));
  std::vector<std::string> names;
  for (const fs::path& m : validated) {
    // Unique even for two maneuvers of one file name in different directories.
    std::string name = "4k-" + m.stem().string();
    while (std::find(names.begin(), names.end(), name) != names.end()) name += "-2";
    names.push_back(name);
    const ValidationFiles out = f.validation(name);
    stages.push_back({"validate-" + name,
                      "Models 4, 4 tuned and 4k against Model 1 on " + m.filename().string(),
                      {"compare", "--vehicle", v, "--maneuver", m.string(), "--models", "1,4",
                       "--reference", "1", "--coeffs", f.coefficientPrefix("eq20").string(),
                       "--variant", "4-tuned=4:" + f.coefficientPrefix("eq20_tuned").string(),
                       "--variant", "4k=4k:" + f.coefficientPrefix("4k").string(), "--dt", "0.005",
                       "--out", out.dir.string()},
                      plus({vehicle, m}, sets),
                      {out.comparison_json, out.fig3_svg}});
  }
  if (!a.no_bench)
    stages.push_back({"bench",
                      "the Fig. 4 timing table, with Simbody's Model 1 in the same run",
                      {"bench", "--vehicle", v, "--maneuver", maneuver.string(), "--coeffs",
                       f.coefficientPrefix("eq20_tuned").string(), "--coeffs-4k",
                       f.coefficientPrefix("4k").string(), "--repeats",
                       std::to_string(a.bench_repeats), "--out", f.bench.string()},
                      plus({vehicle, maneuver}, sets),
                      {f.bench_json}});
  return stages;
}

/// True when every output the stage recorded still has the contents it recorded.
bool outputsUnchanged(const Stage& stage, const PipelineStageState& recorded) {
  for (const fs::path& output : stage.outputs) {
    const auto at = recorded.outputs.find(output.string());
    if (at == recorded.outputs.end() || !fs::exists(output) || at->second != sha256OfFile(output))
      return false;
  }
  return true;
}

/// The recorded stages, each checked for its shape; anything else is ignored with a warning.
PipelineState readState(const fs::path& path) {
  if (!fs::exists(path)) return {};
  try {
    return parsePipelineState(readFileBytes(path, kMaxTextInputBytes), path.string());
  } catch (const std::runtime_error& e) {
    fmt::print(stderr,
               "steercal pipeline: warning: {} is not a pipeline state file this steercal reads "
               "(schema {}); every stage runs\n{}\n",
               path.string().c_str(), kPipelineSchema, e.what());
  }
  return {};
}

}  // namespace

void addPipelineCommand(CLI::App& app) {
  auto args = std::make_shared<PipelineArguments>();
  auto* command = app.add_subcommand(
      "pipeline", "From a vehicle file to a tuned Model 4 and report.html: every stage, resumable");
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command->add_option("--out", args->out, "Output directory")->required();
  command->add_option("--maneuver", args->maneuver,
                      "The reference maneuver: C_r(V), validation and bench");
  command->add_option("--train", args->train, "Training maneuvers of the tuning, comma-separated")
      ->delimiter(',');
  command->add_option("--holdout", args->holdout, "Held-out maneuvers, reported but not tuned on")
      ->delimiter(',');
  command->add_option("--height", args->height, "The sweep's wheel-height range MIN:MAX:N");
  command->add_option("--roll", args->roll, "The sweep's roll range MIN:MAX:N");
  command->add_option("--max-rows", args->max_rows,
                      "The sweep's row limit (steercal sweep --max-rows), for a finer grid");
  command
      ->add_option("--evaluations", args->evaluations,
                   "The tuning's budget of objective evaluations")
      ->check(CLI::Range(17, 100000));
  command->add_option("--bench-repeats", args->bench_repeats, "Repeats of the timing table")
      ->check(CLI::Range(1, 1000));
  command->add_flag("--no-bench", args->no_bench, "Leave out the timing table");
  command->add_flag("--force", args->force, "Run every stage, even those that are up to date");
  command->callback([args] {
    const auto start = std::chrono::steady_clock::now();
    checkOutputDirectory("--out", args->out);
    const fs::path vehicle = fs::absolute(args->vehicle), dir = fs::absolute(args->out);
    fs::create_directories(dir);
    const DirectoryLock lock(dir);  // one pipeline per output directory at a time
    const PipelineFiles files = pipelineFiles(dir);
    const fs::path state_path = files.state_json;
    PipelineState state = args->force ? PipelineState{} : readState(state_path);
    // The vehicle is read here only for the sweep's rack travel; a broken file fails in the
    // check stage, with the check's own message.
    VehicleSpec spec;
    std::string check_error;
    try {
      spec = loadVehicleFile(vehicle);
    } catch (const std::exception& e) {
      check_error = e.what();
    }
    if (!check_error.empty())
      throw CommandError(
          "stage 'check' failed: " + check_error +
          "\n  command: " + commandLine({"check", "--vehicle", vehicle.string()}) +
          "\n  nothing after it ran; fix the vehicle file and run the pipeline again");
    std::vector<report::PipelineStageRecord> records;
    auto saveState = [&] { writeFileAtomically(state_path, pipelineStateText(state)); };
    for (const Stage& stage : pipelineStages(*args, vehicle, spec, files)) {
      report::PipelineStageRecord record{stage.name, stage.purpose, commandLine(stage.args), "ran",
                                         0.0};
      const std::string key = stageKey(stage);
      const auto recorded = state.stages.find(stage.name);
      if (!stage.always && recorded != state.stages.end() && recorded->second.key == key &&
          outputsUnchanged(stage, recorded->second)) {
        record.status = "up to date";
        record.seconds = recorded->second.seconds;
        fmt::print("== {}: up to date, skipped\n", stage.name.c_str());
        std::fflush(stdout);
        records.push_back(record);
        continue;
      }
      // Forget the stage before it runs: if it is stopped half-way, its old key must not
      // vouch for the outputs it has partly replaced.
      if (recorded != state.stages.end()) {
        state.stages.erase(recorded);
        saveState();
      }
      fmt::print("== {}: {}\n   {}\n", stage.name.c_str(), stage.purpose.c_str(),
                 record.command.c_str());
      std::fflush(stdout);
      const auto stage_start = std::chrono::steady_clock::now();
      const std::string error = runSubcommand(stage.args);
      record.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      if (!error.empty())
        throw CommandError(
            "stage '" + stage.name + "' failed: " + error + "\n  command: " + record.command +
            "\n  the stages before it are kept; run the pipeline again to resume from this one");
      std::map<std::string, std::string> outputs;
      for (const fs::path& output : stage.outputs) {
        if (!fs::exists(output))
          throw CommandError("stage '" + stage.name + "' finished but did not write " +
                             output.string() + "\n  command: " + record.command);
        outputs[output.string()] = sha256OfFile(output);
      }
      state.stages[stage.name] = {key, record.command, record.seconds, outputs};
      saveState();
      records.push_back(record);
    }
    report::PipelineReportInputs inputs{
        dir,
        vehicle,
        sha256OfFile(vehicle),
        spec.name,
        records,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
    writeFileAtomically(files.report_html, report::pipelineReportHtml(inputs));
    fmt::print("pipeline done in {:.1f} s: {}\n", inputs.wall_seconds,
               files.report_html.string().c_str());
  });
}

}  // namespace steercal::cli
