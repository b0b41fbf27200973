#include "report/fit_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "report/gnuplot.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/units.hpp"

namespace steercal::report {
namespace {

int nearestZeroIndex(const SweepAxis& axis) {
  int zero = 0;
  for (int i = 1; i < axis.count; ++i)
    if (std::abs(axis.value(i)) < std::abs(axis.value(zero))) zero = i;
  return zero;
}

/// Grid indices of the minimum, the value nearest zero and the maximum of an axis, without
/// repeats.
std::vector<int> lowZeroHigh(const SweepAxis& axis) {
  std::vector<int> picks{0};
  for (int i : {nearestZeroIndex(axis), axis.count - 1})
    if (i != picks.back()) picks.push_back(i);
  return picks;
}

std::string monomialText(const fit::Monomial& m) {
  std::string text;
  auto power = [&](const char* var, int e) {
    if (e == 0) return;
    text += text.empty() ? "" : "·";
    text += var;
    if (e > 1) text += "^" + std::to_string(e);
  };
  power("z", m.z);
  power("r", m.r);
  power("φ", m.phi);
  return text.empty() ? "1" : text;
}

}  // namespace

DisplayUnit displayUnit(fit::Target target) {
  if (target == fit::Target::Delta) return {"steer angle delta", "deg", "rad", kDegreesPerRadian};
  if (target == fit::Target::Gamma) return {"camber gamma", "deg", "rad", kDegreesPerRadian};
  return {std::string("wheel centre ") + "xyz"[fit::wheelCentreAxis(target)], "mm", "m", 1e3};
}

ReportFiles fitReport(const fit::CoefficientFile& file, const SweepResult& sweep,
                      const std::filesystem::path& coefficient_path,
                      const std::filesystem::path& directory) {
  ReportFiles report(directory);
  const std::string stem = coefficient_path.stem().string();
  const fit::SteeringFunction& f = file.function;
  const SweepGrid& g = sweep.grid;
  const int iphi0 = nearestZeroIndex(g.roll);
  const std::vector<int> rolls = f.dependsOnRoll() ? lowZeroHigh(g.roll) : std::vector<int>{iphi0};
  const std::vector<int> heights = lowZeroHigh(g.height);
  const DisplayUnit unit = displayUnit(file.target);

  // Exact points and fitted curves, one data block per (φ, z).
  {
    std::ostringstream exact, fitted;
    for (int iphi : rolls) {
      for (int iz : heights) {
        for (int ir = 0; ir < g.rack.count; ++ir) {
          const SweepPoint& p = sweep.at(file.side, ir, iz, iphi);
          exact << gnuplotNumber(p.rack * 1e3) << ' '
                << gnuplotNumber(p.status == PoseStatus::Ok
                                     ? fit::sampleValue(p, file.target, file.frame) * unit.per_si
                                     : NAN)
                << '\n';
        }
        for (int k = 0; k <= 100; ++k) {
          const double r = f.r_range.min + (f.r_range.max - f.r_range.min) * k / 100.0;
          fitted << gnuplotNumber(r * 1e3) << ' '
                 << gnuplotNumber(f.value(g.height.value(iz), r, g.roll.value(iphi)) * unit.per_si)
                 << '\n';
        }
        exact << "\n\n";
        fitted << "\n\n";
      }
    }
    report.add(stem + "_exact.dat", exact.str());
    report.add(stem + "_fitted.dat", fitted.str());
  }
  // Residual map over (z, r) at the roll nearest zero.
  {
    std::ostringstream map;
    for (int ir = 0; ir < g.rack.count; ++ir) {
      for (int iz = 0; iz < g.height.count; ++iz) {
        const SweepPoint& p = sweep.at(file.side, ir, iz, iphi0);
        const double residual = p.status == PoseStatus::Ok
                                    ? (f.value(p.height, p.rack, p.roll) -
                                       fit::sampleValue(p, file.target, file.frame)) *
                                          unit.per_si
                                    : NAN;
        map << gnuplotNumber(p.rack * 1e3) << ' ' << gnuplotNumber(p.height * 1e3) << ' '
            << gnuplotNumber(residual) << '\n';
      }
      map << '\n';
    }
    report.add(stem + "_residual.dat", map.str());
  }
  const std::string title = fmt::format(
      "{} {}, {} wheel, {} frame", fit::formName(f.form()), fit::targetName(file.target),
      std::string(sideName(file.side)).c_str(), fit::frameName(file.frame));
  {
    std::ostringstream gp;
    gp << "set terminal pngcairo size " << 420 * rolls.size() + 120
       << ",520 font 'sans,10' noenhanced\n"
       << "set datafile missing '?'\nset output '" << stem
       << "_curves.png'\nset multiplot layout 1," << rolls.size() << " title '" << title
       << ": exact (points) and fitted (lines)'\nset grid\nset key top right font ',8'\n"
       << "set xlabel 'rack r [mm]'\nset ylabel '" << unit.quantity << " [" << unit.unit << "]'\n";
    int block = 0;
    for (int iphi : rolls) {
      gp << "set title 'phi = " << fmt::format("{:.1f}", g.roll.value(iphi) * kDegreesPerRadian)
         << " deg'\nplot ";
      for (std::size_t k = 0; k < heights.size(); ++k, ++block) {
        gp << (k ? ", " : "") << "'" << stem << "_exact.dat' index " << block
           << " with points pt 7 ps 0.5 lc " << k + 1 << " notitle, '" << stem
           << "_fitted.dat' index " << block << " with lines lw 2 lc " << k + 1
           << " title 'z = " << fmt::format("{:.0f}", g.height.value(heights[k]) * 1e3) << " mm'";
      }
      gp << "\n";
    }
    gp << "unset multiplot\nset terminal pngcairo size 800,600 font 'sans,10' noenhanced\nset "
          "output '"
       << stem << "_residual.png'\nset title '" << title << ": fitted - exact [" << unit.unit
       << "] at phi = " << fmt::format("{:.1f}", g.roll.value(iphi0) * kDegreesPerRadian)
       << " deg'\nset xlabel 'rack r [mm]'\nset ylabel 'wheel height z [mm]'\n"
       << "set palette defined (-1 'blue', 0 'white', 1 'red')\nset autoscale xfix\nset autoscale "
          "yfix\n"
       << "stats '" << stem
       << "_residual.dat' using 3 nooutput\nlimit = (abs(STATS_min) > abs(STATS_max) ? "
          "abs(STATS_min) : abs(STATS_max))\n"
       // pm3d leaves the cells of unassemblable poses ('?') blank; `with image` cannot.
       << "set cbrange [-limit:limit]\nset view map\nset pm3d map corners2color c1\nsplot '" << stem
       << "_residual.dat' using 1:2:3 with pm3d notitle\n";
    report.add(stem + ".gp", gp.str());
  }
  report.render(stem + ".gp");

  const fit::FitStatistics& s = file.statistics;
  std::ostringstream md;
  md << "# " << title << "\n\n";
  md << "- coefficient file: `" << coefficient_path.string() << "`\n- sweep: `"
     << file.provenance.sweep_file << "`; vehicle `" << file.provenance.vehicle_file
     << "` (SHA-256 `" << file.provenance.vehicle_sha256 << "`)\n";
  md << "- loss: " << fit::lossName(file.loss) << "; validity z "
     << fmt::format("{:.1f}…{:.1f} mm", f.z_range.min * 1e3, f.z_range.max * 1e3) << ", r "
     << fmt::format("{:.1f}…{:.1f} mm", f.r_range.min * 1e3, f.r_range.max * 1e3);
  if (f.phi_range)
    md << ", φ "
       << fmt::format("{:.2f}…{:.2f} deg", f.phi_range->min * kDegreesPerRadian,
                      f.phi_range->max * kDegreesPerRadian);
  md << "\n\n## Residuals (fitted − exact, over the fitted samples)\n\n| samples | RMS ["
     << unit.unit << "] | max [" << unit.unit
     << "] | at z [mm] | at r [mm] | at φ [deg] | R² |\n"
        "|---:|---:|---:|---:|---:|---:|---:|\n";
  md << fmt::format("| {} | {:.5f} | {:.5f} | {:.1f} | {:.1f} | {:.2f} | {:.9f} |\n\n", s.samples,
                    s.rms * unit.per_si, s.max_abs * unit.per_si, s.max_z * 1e3, s.max_r * 1e3,
                    s.max_phi * kDegreesPerRadian, s.r_squared);
  if (f.form() == fit::Form::Spline) {
    const fit::SplineKnots& k = f.knots();
    md << fmt::format(
        "## Knots\n\nCubic B-splines on uniform knots: z {:.1f}…{:.1f} mm in {} intervals, r "
        "{:.1f}…{:.1f} mm in {} intervals; {} control points, in the coefficient file.\n",
        k.z.min * 1e3, k.z.max * 1e3, k.z_intervals, k.r.min * 1e3, k.r.max * 1e3, k.r_intervals,
        k.coefficientCount());
  } else {
    md << "## Coefficients (SI: z and r in m, φ in rad, result in " << unit.si_unit
       << ")\n\n| name | term | value "
          "|\n|---|---|---:|\n";
    for (std::size_t k = 0; k < f.monomials().size(); ++k)
      md << "| " << f.monomials()[k].name << " | " << monomialText(f.monomials()[k]) << " | "
         << fmt::format("{:.10g}", f.coefficients()[k]) << " |\n";
  }
  md << "\n![curves](" << stem << "_curves.png)\n\n![residual map](" << stem << "_residual.png)\n";
  report.add(stem + ".md", md.str());
  return report;
}

}  // namespace steercal::report
