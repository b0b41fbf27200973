// Sweeps: grid order, warm-started results equal to cold solves, and the CSV table.

#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "reference_car.hpp"
#include "steercal/common/units.hpp"
#include "steercal/kinematics/sweep.hpp"
#include "steercal/kinematics/sweep_sidecar.hpp"

namespace steercal {
namespace {

using testing::referenceCar;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted) {
      cells.push_back(cell);
      cell.clear();
    } else
      cell += c;
  }
  cells.push_back(cell);
  return cells;
}

/// The sweep's CSV table, split into cells; the first row is the header.
std::vector<std::vector<std::string>> csvTable(const SweepResult& result) {
  std::ostringstream out;
  writeSweepCsv(result, out);
  std::istringstream in(out.str());
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(splitCsv(line));
  return rows;
}

TEST(Sweep, WarmStartedGridEqualsColdSolvesAtEveryPoint) {
  const SweepGrid grid{
      {-0.0745, 0.0745, 9}, {-0.08, 0.08, 5}, {-6 * kRadiansPerDegree, 6 * kRadiansPerDegree, 3}};
  const SweepResult result = runSweep(referenceCar(), grid);
  ASSERT_EQ(result.points.size(), 2u * 9 * 5 * 3);
  for (Side side : kBothSides) {
    const CornerGeometry g = makeCornerGeometry(referenceCar(), side);
    for (int ir = 0; ir < 9; ++ir) {
      for (int iz = 0; iz < 5; ++iz) {
        CornerSolver cold(g);
        const CornerPose<double> pose = cold.solve(grid.rack.value(ir), grid.height.value(iz));
        for (int iphi = 0; iphi < 3; ++iphi) {
          const SweepPoint& p = result.at(side, ir, iz, iphi);
          ASSERT_EQ(p.status, pose.status);
          EXPECT_EQ(p.side, side);
          EXPECT_EQ(p.rack, grid.rack.value(ir));
          EXPECT_EQ(p.roll, grid.roll.value(iphi));
          const auto c = characteristics(g, pose, p.roll);
          EXPECT_NEAR(p.values.delta_road, c.delta_road, 1e-12);
          EXPECT_NEAR(p.values.gamma_road, c.gamma_road, 1e-12);
          EXPECT_NEAR(p.values.trail, c.trail, 1e-12);
        }
      }
    }
  }
}

TEST(Sweep, CsvHasTheDocumentedHeaderAndRoundTripsNumbers) {
  const SweepGrid grid{{-0.0745, 0.0745, 3}, {-0.08, 0.08, 3}, {0.0, 0.0, 1}};
  const SweepResult result = runSweep(referenceCar(), grid);
  std::ostringstream out;
  writeSweepCsv(result, out);
  const std::string text = out.str();
  const std::string required =
      "side,r_m,z_m,phi_rad,status,delta_chassis_rad,gamma_chassis_rad,delta_road_rad,gamma_road_"
      "rad,"
      "toe_rad,caster_rad,kpi_rad,scrub_radius_m,trail_m,wc_x_m,wc_y_m,wc_z_m,wc_travel_m,ddelta_"
      "dr,ddelta_dz";
  EXPECT_EQ(text.rfind(required, 0), 0u) << text.substr(0, text.find('\n'));
  const auto table = csvTable(result);
  ASSERT_EQ(table.size(), result.points.size() + 1);
  for (std::size_t row = 1; row < table.size(); ++row) {
    const auto& cells = table[row];
    ASSERT_EQ(cells.size(), table[0].size());
    const SweepPoint& p = result.points[row - 1];
    EXPECT_EQ(cells[0], sideName(p.side));
    EXPECT_EQ(cells[4], "ok");
    double delta = 0.0;
    std::from_chars(cells[5].data(), cells[5].data() + cells[5].size(), delta);
    EXPECT_EQ(delta, p.values.delta_chassis) << "numbers must read back bit for bit";
  }
}

TEST(Sweep, PosesThatCannotAssembleHaveAStatusAReasonAndNoValues) {
  const SweepGrid grid{{0.0, 0.09, 2}, {0.0, 0.0, 1}, {0.0, 0.0, 1}};
  const SweepResult result = runSweep(referenceCar(), grid);
  const auto table = csvTable(result);
  int failures = 0;
  for (std::size_t row = 1; row < table.size(); ++row) {
    const auto& cells = table[row];
    if (cells[4] == "ok") continue;
    ++failures;
    EXPECT_EQ(cells[4], "rack_beyond_travel");
    for (std::size_t i = 5; i + 1 < cells.size(); ++i)
      EXPECT_TRUE(cells[i].empty()) << table[0][i] << " = " << cells[i];
    EXPECT_NE(cells.back().find("rack travel"), std::string::npos);
  }
  EXPECT_EQ(failures, 2);  // r = 90 mm on both sides
  EXPECT_EQ(result.okCount(), 2u);
}

TEST(Sweep, RejectsAnEmptyAxis) {
  EXPECT_THROW(runSweep(referenceCar(), {{0, 0, 0}, {0, 0, 1}, {0, 0, 1}}), std::invalid_argument);
}

}  // namespace
}  // namespace steercal

namespace steercal {
namespace {

std::filesystem::path scratchFile(const std::string& name) {
  auto dir =
      std::filesystem::temp_directory_path() / ("steercal_sweep_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(SweepAxis, SymmetricAxesAreExactlyAntisymmetricWithAnExactZero) {
  for (const SweepAxis axis :
       {SweepAxis{-0.0745, 0.0745, 41},
        SweepAxis{-6 * kRadiansPerDegree, 6 * kRadiansPerDegree, 11}, SweepAxis{-0.08, 0.08, 21}}) {
    for (int i = 0; i < axis.count; ++i) EXPECT_EQ(axis.value(i), -axis.value(axis.count - 1 - i));
    EXPECT_EQ(axis.value(axis.count / 2), 0.0);
    EXPECT_EQ(axis.value(0), axis.min);
    EXPECT_EQ(axis.value(axis.count - 1), axis.max);
  }
}

TEST(SweepCsv, ReadsBackWhatWasWrittenBitForBit) {
  // Includes rows that failed, whose reasons contain commas.
  const SweepGrid grid{
      {-0.0745, 0.09, 5}, {-0.08, 0.08, 3}, {-6 * kRadiansPerDegree, 6 * kRadiansPerDegree, 3}};
  const SweepResult written = runSweep(referenceCar(), grid);
  ASSERT_LT(written.okCount(), written.points.size());
  const auto path = scratchFile("roundtrip.csv");
  {
    std::ofstream out(path);
    writeSweepCsv(written, out);
  }
  const SweepResult read = readSweepCsv(path);
  EXPECT_EQ(read.grid.rack.count, 5);
  EXPECT_EQ(read.grid.rack.max, 0.09);
  EXPECT_EQ(read.grid.roll.count, 3);
  ASSERT_EQ(read.points.size(), written.points.size());
  for (std::size_t i = 0; i < read.points.size(); ++i) {
    const SweepPoint &a = read.points[i], &b = written.points[i];
    EXPECT_EQ(a.side, b.side);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(sweepPointValues(a), sweepPointValues(b));
  }
}

std::string sweepText() {
  const SweepResult result =
      runSweep(referenceCar(), {{-0.01, 0.01, 2}, {0.0, 0.0, 1}, {0.0, 0.0, 1}});
  std::ostringstream out;
  writeSweepCsv(result, out);
  return out.str();
}

void expectReadError(const std::string& text, std::initializer_list<std::string> parts) {
  const auto path = scratchFile("bad.csv");
  writeText(path, text);
  try {
    readSweepCsv(path);
    ADD_FAILURE() << "accepted";
  } catch (const SweepFileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    for (const auto& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << message << "\n lacks " << part;
  }
}

// A directory given as the sweep used to fail inside the stream with
// "basic_filebuf::underflow error reading the file", naming no file.
TEST(SweepCsv, ADirectoryIsRefusedNamingIt) {
  const auto dir = scratchFile("not_a_table");
  std::filesystem::create_directories(dir);
  try {
    readSweepCsv(dir);
    ADD_FAILURE() << "accepted";
  } catch (const SweepFileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(dir.string()), std::string::npos) << message;
    EXPECT_NE(message.find("Is a directory"), std::string::npos) << message;
    EXPECT_EQ(message.find("basic_filebuf"), std::string::npos) << message;
  }
}

TEST(SweepCsv, MalformedTablesAreRejectedWithLineColumnAndValue) {
  const std::string good = sweepText();
  std::string bad_number = good;
  bad_number.replace(bad_number.find("left,") + 5, 5, "abc");
  expectReadError(bad_number, {":2:", "column 'r_m'", "got 'abc", "a finite number"});
  std::string bad_status = good;
  bad_status.replace(bad_status.find(",ok,"), 4, ",fine,");
  expectReadError(bad_status, {":2:", "column 'status'", "got 'fine'"});
  expectReadError("side,r\n", {":1:", "(header)", "the columns side,r_m"});
  expectReadError(good.substr(0, good.rfind('\n', good.size() - 2) + 1),
                  {"rows", "both sides at every grid point (2 r × 1 z × 1 phi)",
                   "none is for right at r_m 0.01, z_m 0, phi_rad 0"});
  expectReadError("", {":1:", "the header row"});
}

// The table with `to` in place of `from` in the r column of every row.
std::string withRackValue(const std::string& table, const std::string& from,
                          const std::string& to) {
  std::istringstream in(table);
  std::string out, line;
  while (std::getline(in, line)) {
    const std::size_t start = line.find(',') + 1, end = line.find(',', start);
    if (line.compare(start, end - start, from) == 0) line.replace(start, end - start, to);
    out += line + "\n";
  }
  return out;
}

TEST(SweepCsv, AGridThatIsNotEvenlySpacedIsRefusedAtItsFirstWrongValue) {
  const SweepResult result =
      runSweep(referenceCar(), {{-0.02, 0.02, 5}, {0.0, 0.0, 1}, {0.0, 0.0, 1}});
  std::ostringstream table;
  writeSweepCsv(result, table);
  expectReadError(withRackValue(table.str(), "0.02", "0.05"),
                  {":3:", "column 'r_m': got '-0.00999999",
                   "expected an evenly spaced grid: value 2 of the 5 from -0.02 to 0.05 is"});
}

SweepSidecar exampleSidecar() {
  SweepSidecar s;
  s.tool_version = "0.1.0";
  s.vehicle_file = "data/vehicles/reference.yaml";
  s.vehicle_sha256 = std::string(64, 'a');
  s.vehicle_name = "reference";
  s.table = "sweep.csv";
  s.table_sha256 = std::string(64, 'b');
  s.grid = {{-0.0745, 0.0745, 41}, {-0.08, 0.08, 21}, {-0.1, 0.1, 11}};
  s.row_order = "side, r, z, phi (phi fastest)";
  s.columns = sweepCsvColumns();
  s.conventions = {{"axes", "ISO 8855"}, {"z", "+ bump"}};
  s.residual_tolerance = 1e-12;
  s.rows_total = 2 * 41 * 21 * 11;
  s.rows_by_status = {{"ok", s.rows_total}};
  return s;
}

TEST(SweepSidecar, RoundTripsBitForBit) {
  const std::string text = sweepSidecarText(exampleSidecar());
  const SweepSidecar back = parseSweepSidecar(text, "sweep.json");
  EXPECT_EQ(sweepSidecarText(back), text);
  EXPECT_EQ(back.grid.rack.min, -0.0745);
  EXPECT_EQ(back.grid.roll.count, 11);
  EXPECT_EQ(back.rows_by_status.at("ok"), back.rows_total);
}

TEST(SweepSidecar, ReportsEveryProblemAtOnce) {
  std::string text = sweepSidecarText(exampleSidecar());
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("\"count\": 41", "\"count\": \"41\"");
  replace("\"table_sha256\":", "\"table_sha265\":");
  replace("\"travel_limits_enforced\": true", "\"travel_limits_enforced\": 1");
  try {
    parseSweepSidecar(text, "sweep.json");
    FAIL() << "accepted";
  } catch (const SweepSidecarError& e) {
    ASSERT_EQ(e.problems().size(), 4u) << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find("grid.r_m.count: got \"41\"; expected a whole number"), std::string::npos)
        << what;
    EXPECT_NE(what.find("solver.travel_limits_enforced: got 1; expected true or false"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("table_sha265: got an unknown key; expected a key of the top level; "
                        "did you mean table_sha256?"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("table_sha256: got nothing (key missing)"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace steercal
