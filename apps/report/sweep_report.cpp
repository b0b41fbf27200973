#include "report/sweep_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "report/gnuplot.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/units.hpp"
#include "steercal/common/version.hpp"

namespace steercal::report {
namespace {

constexpr double kBumpReference = 0.025;  // m: gradients are quoted per 25 mm, as is usual

/// Index of the grid value nearest to zero, or −1 when the axis does not contain zero.
int indexOfZero(const SweepAxis& axis) {
  for (int i = 0; i < axis.count; ++i)
    if (std::abs(axis.value(i)) <= 1e-12 * std::max(1.0, std::abs(axis.max - axis.min))) return i;
  return -1;
}

std::string cell(const SweepPoint& p, double value, double scale, int decimals = 3) {
  if (p.status != PoseStatus::Ok) return "–";
  std::string text = fmt::format("{:.{}f}", value * scale, decimals);
  // A value that rounds to zero is shown as 0, without the sign of its rounding error.
  if (text.find_first_not_of("-0.") == std::string::npos && text[0] == '-') text.erase(0, 1);
  return text;
}

void writeDesignTable(std::ostream& md, const SweepPoint& left, const SweepPoint& right) {
  md << "| quantity | unit | left | right |\n|---|---|---:|---:|\n";
  struct Row {
    const char* name;
    const char* unit;
    double scale;
    double CornerCharacteristics<double>::*field;
  };
  const Row rows[] = {
      {"steer angle δ (chassis)", "deg", kDegreesPerRadian,
       &CornerCharacteristics<double>::delta_chassis},
      {"camber γ (chassis)", "deg", kDegreesPerRadian,
       &CornerCharacteristics<double>::gamma_chassis},
      {"toe (toe-in +)", "deg", kDegreesPerRadian, &CornerCharacteristics<double>::toe},
      {"caster", "deg", kDegreesPerRadian, &CornerCharacteristics<double>::caster},
      {"kingpin inclination", "deg", kDegreesPerRadian,
       &CornerCharacteristics<double>::kingpin_inclination},
      {"scrub radius (outboard +)", "mm", 1e3, &CornerCharacteristics<double>::scrub_radius},
      {"mechanical trail", "mm", 1e3, &CornerCharacteristics<double>::trail},
  };
  for (const Row& row : rows)
    md << "| " << row.name << " | " << row.unit << " | "
       << cell(left, left.values.*row.field, row.scale) << " | "
       << cell(right, right.values.*row.field, row.scale) << " |\n";
  md << "| ∂δ/∂r | deg/mm | " << cell(left, left.ddelta_dr, kDegreesPerRadian * 1e-3, 4) << " | "
     << cell(right, right.ddelta_dr, kDegreesPerRadian * 1e-3, 4) << " |\n";
  md << "| ∂δ/∂z | deg/mm | " << cell(left, left.ddelta_dz, kDegreesPerRadian * 1e-3, 4) << " | "
     << cell(right, right.ddelta_dz, kDegreesPerRadian * 1e-3, 4) << " |\n\n";
}

/// The ideal (Ackermann) outer-wheel angle for an inner-wheel angle: cot δo − cot δi = t/L.
double ackermannOuter(double inner, double track, double wheelbase) {
  return std::atan(1.0 / (1.0 / std::tan(inner) + track / wheelbase));
}

void writeSteering(std::ostream& md, const VehicleSpec& spec, const SweepResult& s, int iz0,
                   int ir0, int iphi0) {
  const SweepPoint& centre = s.at(Side::Left, ir0, iz0, iphi0);
  if (centre.status != PoseStatus::Ok) return;
  const double gain = centre.ddelta_dr;  // rad/m
  md << "## Steering\n\n";
  md << fmt::format("- Steer gain at centre: {:.4f} deg per mm of rack (left wheel). ",
                    gain * kDegreesPerRadian * 1e-3);
  md << (gain < 0 ? "**Positive r (rack to the left) steers the car to the right**; negative r "
                    "steers it to the left.\n"
                  : "**Positive r (rack to the left) steers the car to the left.**\n");
  const double c = spec.steering.rack_pinion_gain;
  md << fmt::format(
      "- Overall steering ratio at centre: {:.2f} : 1 (pinion angle per road-wheel angle, "
      "with the rack-pinion gain c = {:.4f} m/rad).\n",
      1.0 / (std::abs(gain) * c), c);
  const int last = s.grid.rack.count - 1;
  const SweepPoint& left_at_min = s.at(Side::Left, 0, iz0, iphi0);
  const SweepPoint& right_at_min = s.at(Side::Right, 0, iz0, iphi0);
  const SweepPoint& left_at_max = s.at(Side::Left, last, iz0, iphi0);
  const SweepPoint& right_at_max = s.at(Side::Right, last, iz0, iphi0);
  md << fmt::format(
      "- At r = {:.1f} mm: δ_left = {} deg, δ_right = {} deg. At r = {:.1f} mm: δ_left = {} "
      "deg, δ_right = {} deg.\n",
      s.grid.rack.min * 1e3,
      cell(left_at_min, left_at_min.values.delta_chassis, kDegreesPerRadian).c_str(),
      cell(right_at_min, right_at_min.values.delta_chassis, kDegreesPerRadian).c_str(),
      s.grid.rack.max * 1e3,
      cell(left_at_max, left_at_max.values.delta_chassis, kDegreesPerRadian).c_str(),
      cell(right_at_max, right_at_max.values.delta_chassis, kDegreesPerRadian).c_str());
  // Ackermann at the lock that turns the car left: the left wheel is the inner one. Only
  // when the grid reaches the lock, and only for a real turn.
  const bool left_turn_at_min = gain < 0;
  const double lock = spec.steering.rack_travel;
  const double lock_rack = left_turn_at_min ? s.grid.rack.min : s.grid.rack.max;
  const SweepPoint& inner = left_turn_at_min ? left_at_min : left_at_max;
  const SweepPoint& outer = left_turn_at_min ? right_at_min : right_at_max;
  const bool at_lock =
      std::abs(std::abs(lock_rack) - lock) <= 1e-9 && (lock_rack < 0) == left_turn_at_min;
  if (at_lock && inner.status == PoseStatus::Ok && outer.status == PoseStatus::Ok &&
      std::abs(inner.values.delta_chassis) > 1e-3) {
    const double track = spec.front.corner(Side::Left)[FrontPoint::SPINDLE].y() -
                         spec.front.corner(Side::Right)[FrontPoint::SPINDLE].y();
    const double wheelbase = -spec.rear.corner(Side::Left)[RearPoint::SPINDLE].x();
    const double di = std::abs(inner.values.delta_chassis),
                 dout = std::abs(outer.values.delta_chassis);
    const double ideal = ackermannOuter(di, track, wheelbase);
    if (std::abs(di - ideal) >= 1e-6)
      md << fmt::format(
          "- Ackermann at full lock (left turn): inner {:.2f} deg, outer {:.2f} deg; the ideal "
          "outer angle for track {:.3f} m and wheelbase {:.3f} m is {:.2f} deg, so this is {:.0f} "
          "% "
          "Ackermann.\n",
          di * kDegreesPerRadian, dout * kDegreesPerRadian, track, wheelbase,
          ideal * kDegreesPerRadian, 100.0 * (di - dout) / (di - ideal));
  }
  md << "\n";
}

void writeTravel(std::ostream& md, const SweepResult& s, int iz0, int ir0, int iphi0) {
  md << "## Wheel travel (rack centred)\n\n";
  md << "z is the vertical travel of the LCA ball joint LCA_U (docs/conventions.md); the "
        "wheel-centre travel "
        "is given beside it.\n\n";
  md << "| quantity | unit | left | right |\n|---|---|---:|---:|\n";
  const SweepPoint& l = s.at(Side::Left, ir0, iz0, iphi0);
  const SweepPoint& r = s.at(Side::Right, ir0, iz0, iphi0);
  const double per = kBumpReference * kDegreesPerRadian;
  md << "| bump steer, toe change per 25 mm of z (toe-in +) | deg | " << cell(l, -l.ddelta_dz, per)
     << " | " << cell(r, r.ddelta_dz, per) << " |\n";
  md << "| camber change per 25 mm of z | deg | " << cell(l, l.dgamma_dz, per) << " | "
     << cell(r, r.dgamma_dz, per) << " |\n";
  const int last = s.grid.height.count - 1;
  for (int iz : {0, last}) {
    const SweepPoint& lz = s.at(Side::Left, ir0, iz, iphi0);
    const SweepPoint& rz = s.at(Side::Right, ir0, iz, iphi0);
    const std::string at = fmt::format("at z = {:.0f} mm", s.grid.height.value(iz) * 1e3);
    md << "| wheel-centre travel " << at << " | mm | "
       << cell(lz, lz.values.wheel_centre_travel, 1e3, 1) << " | "
       << cell(rz, rz.values.wheel_centre_travel, 1e3, 1) << " |\n";
    md << "| toe " << at << " | deg | " << cell(lz, lz.values.toe, kDegreesPerRadian) << " | "
       << cell(rz, rz.values.toe, kDegreesPerRadian) << " |\n";
    md << "| camber " << at << " | deg | " << cell(lz, lz.values.gamma_chassis, kDegreesPerRadian)
       << " | " << cell(rz, rz.values.gamma_chassis, kDegreesPerRadian) << " |\n";
    md << "| caster " << at << " | deg | " << cell(lz, lz.values.caster, kDegreesPerRadian) << " | "
       << cell(rz, rz.values.caster, kDegreesPerRadian) << " |\n";
    md << "| kingpin inclination " << at << " | deg | "
       << cell(lz, lz.values.kingpin_inclination, kDegreesPerRadian) << " | "
       << cell(rz, rz.values.kingpin_inclination, kDegreesPerRadian) << " |\n";
  }
  md << "\n";
}

void writeRoll(std::ostream& md, const SweepResult& s, int iz0, int ir0) {
  if (s.grid.roll.count < 2) return;
  md << "## Road frame\n\nRoad-frame angles are the chassis-frame ones seen from the road with the "
        "chassis rolled by φ (docs/conventions.md). At design z and r:\n\n";
  md << "| φ [deg] | δ_road left [deg] | δ_road right [deg] | γ_road left [deg] | γ_road right "
        "[deg] |\n"
        "|---:|---:|---:|---:|---:|\n";
  for (int iphi : {0, s.grid.roll.count - 1}) {
    const SweepPoint& l = s.at(Side::Left, ir0, iz0, iphi);
    const SweepPoint& r = s.at(Side::Right, ir0, iz0, iphi);
    md << fmt::format("| {:.2f} | ", s.grid.roll.value(iphi) * kDegreesPerRadian)
       << cell(l, l.values.delta_road, kDegreesPerRadian, 4) << " | "
       << cell(r, r.values.delta_road, kDegreesPerRadian, 4) << " | "
       << cell(l, l.values.gamma_road, kDegreesPerRadian) << " | "
       << cell(r, r.values.gamma_road, kDegreesPerRadian) << " |\n";
  }
  md << "\n";
}

void writeStatusSummary(std::ostream& md, const SweepResult& s) {
  std::map<std::string, std::pair<std::size_t, std::string>> by_status;
  for (const SweepPoint& p : s.points) {
    auto& entry = by_status[std::string(statusWord(p.status))];
    if (entry.first++ == 0) entry.second = p.reason;
  }
  md << "## Assembly\n\n| status | rows | first reason |\n|---|---:|---|\n";
  for (const auto& [word, entry] : by_status)
    md << "| " << word << " | " << entry.first << " | "
       << (entry.second.empty() ? "" : entry.second) << " |\n";
  md << "\n";
}

/// Five evenly spread z rows for the steering plot, always including z = 0 when present.
std::vector<int> plotHeights(const SweepAxis& axis) {
  std::vector<int> rows;
  const int n = axis.count;
  for (int k = 0; k < 5 && k < n; ++k) {
    const int i = n == 1 ? 0 : static_cast<int>(std::lround(k * (n - 1) / 4.0));
    if (rows.empty() || rows.back() != i) rows.push_back(i);
  }
  return rows;
}

void addPlots(ReportFiles& report, const SweepResult& s, int ir0, int iphi0) {
  const std::vector<int> heights = plotHeights(s.grid.height);
  {
    std::ostringstream dat;
    for (Side side : kBothSides) {
      for (int iz : heights) {
        dat << "# side " << sideName(side) << " z_mm " << s.grid.height.value(iz) * 1e3 << '\n';
        for (int ir = 0; ir < s.grid.rack.count; ++ir) {
          const SweepPoint& p = s.at(side, ir, iz, iphi0);
          dat << gnuplotNumber(p.rack * 1e3) << ' '
              << gnuplotNumber(
                     p.status == PoseStatus::Ok ? p.values.delta_chassis * kDegreesPerRadian : NAN)
              << '\n';
        }
        dat << "\n\n";
      }
    }
    report.add("steer_vs_rack.dat", dat.str());
  }
  {
    std::ostringstream dat;
    dat << "# z_mm toe_left toe_right camber_left camber_right wc_travel_left_mm "
           "wc_travel_right_mm\n";
    for (int iz = 0; iz < s.grid.height.count; ++iz) {
      const SweepPoint& l = s.at(Side::Left, ir0, iz, iphi0);
      const SweepPoint& r = s.at(Side::Right, ir0, iz, iphi0);
      auto v = [](const SweepPoint& p, double value) {
        return gnuplotNumber(p.status == PoseStatus::Ok ? value : NAN);
      };
      dat << gnuplotNumber(l.height * 1e3) << ' ' << v(l, l.values.toe * kDegreesPerRadian) << ' '
          << v(r, r.values.toe * kDegreesPerRadian) << ' '
          << v(l, l.values.gamma_chassis * kDegreesPerRadian) << ' '
          << v(r, r.values.gamma_chassis * kDegreesPerRadian) << ' '
          << v(l, l.values.wheel_centre_travel * 1e3) << ' '
          << v(r, r.values.wheel_centre_travel * 1e3) << '\n';
    }
    report.add("travel.dat", dat.str());
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600 font 'sans,11' noenhanced\nset datafile missing '?'\n"
        "set grid\nset key outside right\n";
  gp << "set output 'steer_vs_rack.png'\nset title 'Steer angle vs rack displacement (chassis "
        "frame, "
        "phi = 0)'\nset xlabel 'rack r [mm] (+ = rack to the left)'\nset ylabel 'steer angle delta "
        "[deg] "
        "(+ = left)'\nplot ";
  int block = 0;
  for (Side side : kBothSides) {
    for (std::size_t k = 0; k < heights.size(); ++k, ++block) {
      gp << (block ? ", \\\n     " : "") << "'steer_vs_rack.dat' index " << block
         << " with lines lw 2 lc " << k + 1 << " dt " << (side == Side::Left ? 1 : 2) << " title '"
         << sideName(side)
         << ", z = " << fmt::format("{:.0f}", s.grid.height.value(heights[k]) * 1e3) << " mm'";
    }
  }
  gp << "\nset output 'bump_steer.png'\nset title 'Bump steer (rack centred)'\nset xlabel "
        "'LCA_U travel z [mm] (+ = bump)'\nset ylabel 'toe [deg] (+ = toe-in)'\n"
        "plot 'travel.dat' using 1:2 with linespoints lw 2 title 'left', '' using 1:3 with "
        "linespoints "
        "lw 2 dt 2 title 'right'\n";
  gp << "set output 'camber_vs_z.png'\nset title 'Camber vs wheel height (rack centred)'\nset "
        "ylabel "
        "'camber [deg] (+ = top outward)'\nplot 'travel.dat' using 1:4 with linespoints lw 2 title "
        "'left', '' "
        "using 1:5 with linespoints lw 2 dt 2 title 'right'\n";
  report.add("plots.gp", gp.str());
  report.render("plots.gp");
}

}  // namespace

ReportFiles sweepReport(const VehicleSpec& spec, const SweepResult& s,
                        const SweepProvenance& provenance, const std::filesystem::path& directory) {
  ReportFiles report(directory);
  const int iz0 = indexOfZero(s.grid.height), ir0 = indexOfZero(s.grid.rack),
            iphi0 = indexOfZero(s.grid.roll);
  std::ostringstream md;
  md << "# Front-suspension kinematics: " << spec.name << "\n\n";
  md << "- vehicle file: `" << provenance.vehicle_file << "` (SHA-256 `"
     << provenance.vehicle_sha256 << "`)\n";
  md << "- sweep table: `" << provenance.sweep_csv << "`\n";
  md << fmt::format(
      "- grid: r {:.1f}…{:.1f} mm ({}), z {:.1f}…{:.1f} mm ({}), φ {:.2f}…{:.2f} deg ({}); {} "
      "rows, {} ok\n",
      s.grid.rack.min * 1e3, s.grid.rack.max * 1e3, s.grid.rack.count, s.grid.height.min * 1e3,
      s.grid.height.max * 1e3, s.grid.height.count, s.grid.roll.min * kDegreesPerRadian,
      s.grid.roll.max * kDegreesPerRadian, s.grid.roll.count, s.points.size(), s.okCount());
  md << "- steercal " << kToolVersion
     << "; conventions of docs/conventions.md (ISO 8855; δ + left; γ + top "
        "outward; toe-in +)\n\n";
  if (iz0 < 0 || ir0 < 0 || iphi0 < 0) {
    md << "The grid does not contain the design position (r = 0, z = 0, φ = 0), so the design "
          "figures are omitted; the plots use the first roll value.\n\n";
  } else {
    md << "## Design position\n\n";
    writeDesignTable(md, s.at(Side::Left, ir0, iz0, iphi0), s.at(Side::Right, ir0, iz0, iphi0));
    writeSteering(md, spec, s, iz0, ir0, iphi0);
    writeTravel(md, s, iz0, ir0, iphi0);
    writeRoll(md, s, iz0, ir0);
  }
  writeStatusSummary(md, s);
  addPlots(report, s, std::max(ir0, 0), std::max(iphi0, 0));
  md << "## Figures\n\n![steer vs rack](steer_vs_rack.png)\n\n![bump steer](bump_steer.png)\n\n"
        "![camber vs z](camber_vs_z.png)\n";
  report.add("characteristics.md", md.str());
  return report;
}

}  // namespace steercal::report
