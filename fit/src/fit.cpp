#include "steercal/fit/fit.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

namespace steercal::fit {
namespace {

/// Each variable divided by its largest magnitude in the data, so every column of the
/// design matrix is O(1).
struct Scaling : VariableScaling {
  static Scaling of(const std::vector<FitSample>& samples) {
    Scaling s;
    s.z = s.r = s.phi = 0.0;
    for (const FitSample& x : samples) {
      s.z = std::max(s.z, std::abs(x.z));
      s.r = std::max(s.r, std::abs(x.r));
      s.phi = std::max(s.phi, std::abs(x.phi));
    }
    for (double* v : {&s.z, &s.r, &s.phi})
      if (*v == 0.0) *v = 1.0;
    return s;
  }
  double factor(const Monomial& m) const {
    return std::pow(z, m.z) * std::pow(r, m.r) * std::pow(phi, m.phi);
  }
};

Range extent(const std::vector<FitSample>& samples, double FitSample::*member) {
  Range range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const FitSample& s : samples) {
    range.min = std::min(range.min, s.*member);
    range.max = std::max(range.max, s.*member);
  }
  return range;
}

/// One interval per two spacings of the samples' distinct values of `member`.
int automaticIntervals(const std::vector<FitSample>& samples, double FitSample::*member) {
  std::set<double> distinct;
  for (const FitSample& s : samples) distinct.insert(s.*member);
  const std::size_t spacings = distinct.empty() ? 0 : distinct.size() - 1;
  return static_cast<int>(
      std::clamp<std::size_t>(spacings / 2, 1, static_cast<std::size_t>(kMaxSplineIntervals)));
}

/// The values of `values` in [low, high], and the one on either side of them when there is one.
std::pair<std::set<double>::const_iterator, std::set<double>::const_iterator> widenedByOne(
    const std::set<double>& values, double low, double high) {
  auto begin = values.lower_bound(low), end = values.upper_bound(high);
  if (begin != values.begin()) --begin;
  if (end != values.end()) ++end;
  return {begin, end};
}

/// The bspline's knots span the samples; the cells without one are recorded (an empty list
/// when there are none).
SplineKnots knotsOver(const std::vector<FitSample>& samples, const FitOptions& options) {
  const auto& n = options.spline_intervals;
  SplineKnots knots{extent(samples, &FitSample::z),
                    extent(samples, &FitSample::r),
                    n.z > 0 ? n.z : automaticIntervals(samples, &FitSample::z),
                    n.r > 0 ? n.r : automaticIntervals(samples, &FitSample::r),
                    {}};
  if (!(knots.z.min < knots.z.max && knots.r.min < knots.r.max)) return knots;
  // A cell is sampled when every grid point in it, on its edges and one spacing beyond them
  // has a sample. The linkage's reach ends somewhere in the gap after the last pose the sweep
  // could assemble, and beside that end δ(r) has a square-root branch point that no spline
  // follows (docs/fit.md, "Beside a pose beyond reach").
  std::set<double> zs, rs;
  std::set<std::pair<double, double>> present;
  for (const FitSample& s : samples) {
    zs.insert(s.z);
    rs.insert(s.r);
    present.insert({s.z, s.r});
  }
  const double hz = (knots.z.max - knots.z.min) / knots.z_intervals,
               hr = (knots.r.max - knots.r.min) / knots.r_intervals;
  std::vector<std::uint8_t> sampled(knots.cellCount(), 1);
  for (int i = 0; i < knots.z_intervals; ++i)
    for (int j = 0; j < knots.r_intervals; ++j) {
      const double z0 = knots.z.min + i * hz, r0 = knots.r.min + j * hr;
      const auto [z_begin, z_end] = widenedByOne(zs, z0 - 1e-9 * hz, z0 + hz * (1 + 1e-9));
      const auto [r_begin, r_end] = widenedByOne(rs, r0 - 1e-9 * hr, r0 + hr * (1 + 1e-9));
      bool complete = true;
      for (auto z = z_begin; complete && z != z_end; ++z)
        for (auto r = r_begin; complete && r != r_end; ++r) complete = present.count({*z, *r}) > 0;
      sampled[static_cast<std::size_t>(i * knots.r_intervals + j)] = complete ? 1 : 0;
    }
  if (std::find(sampled.begin(), sampled.end(), 0) != sampled.end())
    knots.sampled_cells = std::move(sampled);
  return knots;
}

/// Row-major matrix of the basis at each sample, times the weight: the scaled monomials, or
/// the B-splines. A bspline's rows are followed by its smoothing rows (docs/fit.md): the
/// second differences of neighbouring coefficients along z and along r, which decide the
/// coefficients of basis functions no sample reaches (rows beyond the travel).
struct Design {
  std::vector<std::string> names;  // of the columns, for messages
  std::vector<double> unscale_factor;
  Scaling scaling;
  std::vector<double> rows;
  std::size_t columns = 0, sample_rows = 0;
  Design(const std::vector<FitSample>& samples, const FitOptions& options)
      : scaling(options.form == Form::Spline ? Scaling{} : Scaling::of(samples)),
        sample_rows(samples.size()) {
    if (options.form == Form::Spline) {
      splineRows(samples, options);
    } else {
      monomialRows(samples, options);
    }
  }
  std::size_t rowCount() const { return rows.size() / std::max<std::size_t>(columns, 1); }
  const double* row(std::size_t i) const { return &rows[i * columns]; }
  /// Coefficients the samples cannot determine: their column is zero, or the columns are
  /// dependent (smallest eigenvalue of AᵀA negligible against the largest).
  void requireDetermined(Form form) const {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        a(rows.data(), static_cast<Eigen::Index>(rowCount()), static_cast<Eigen::Index>(columns));
    std::string zero;
    for (std::size_t k = 0; k < columns; ++k)
      if (a.col(static_cast<Eigen::Index>(k)).cwiseAbs().maxCoeff() == 0.0) zero += " " + names[k];
    if (!zero.empty())
      throw std::invalid_argument(
          "the samples do not determine the coefficients" + zero +
          (form == Form::Spline
               ? " (no sample lies under their basis functions); use fewer intervals, or more "
                 "smoothing"
               : " (their variables do not vary over the fitted samples)"));
    const Eigen::MatrixXd normal = a.transpose() * a;
    const Eigen::VectorXd eigenvalues =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(normal).eigenvalues();
    if (!(eigenvalues.minCoeff() > 1e-13 * eigenvalues.maxCoeff()))
      throw std::invalid_argument(
          "the samples do not determine all coefficients: the design matrix is rank "
          "deficient or too ill-conditioned " +
          std::string(form == Form::Spline
                          ? "(knot intervals without samples enough to shape them); use fewer "
                            "intervals, or more smoothing"
                          : "(too few distinct values of some variable for its degree, or "
                            "degrees too high for this basis); lower the degrees"));
  }
  std::vector<double> unscale(const std::vector<double>& scaled) const {
    std::vector<double> si(columns);
    for (std::size_t k = 0; k < columns; ++k) si[k] = scaled[k] / unscale_factor[k];
    return si;
  }

 private:
  void monomialRows(const std::vector<FitSample>& samples, const FitOptions& options) {
    const std::vector<Monomial> monomials = formMonomials(options.form, options.degrees);
    columns = monomials.size();
    for (const Monomial& m : monomials) {
      names.push_back(m.name);
      unscale_factor.push_back(scaling.factor(m));
    }
    rows.resize(samples.size() * columns);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const FitSample& x = samples[i];
      for (std::size_t k = 0; k < columns; ++k) {
        const Monomial& m = monomials[k];
        rows[i * columns + k] = x.weight * std::pow(x.z / scaling.z, m.z) *
                                std::pow(x.r / scaling.r, m.r) *
                                std::pow(x.phi / scaling.phi, m.phi);
      }
    }
  }
  void splineRows(const std::vector<FitSample>& samples, const FitOptions& options) {
    const SplineKnots knots = knotsOver(samples, options);
    requireValidKnots(knots);
    const int nz = knots.zBasisCount(), nr = knots.rBasisCount();
    columns = knots.coefficientCount();
    for (int i = 0; i < nz; ++i)
      for (int j = 0; j < nr; ++j) names.push_back(fmt::format("c_{}_{}", i, j));
    unscale_factor.assign(columns, 1.0);
    // The basis at a sample is the spline whose coefficient k is 1 and the rest 0.
    std::vector<double> unit(columns, 0.0);
    rows.assign(samples.size() * columns, 0.0);
    for (std::size_t k = 0; k < columns; ++k) {
      unit[k] = 1.0;
      const SteeringFunction basis(knots, unit);
      for (std::size_t i = 0; i < samples.size(); ++i)
        rows[i * columns + k] = samples[i].weight * basis.value(samples[i].z, samples[i].r, 0.0);
      unit[k] = 0.0;
    }
    // Each smoothing row weighs sqrt(λ·N/P) for N samples and P rows: λ is the penalty's
    // share of the data's total weight.
    const std::size_t penalties = static_cast<std::size_t>((nz - 2) * nr + nz * (nr - 2));
    const double w = std::sqrt(options.smoothing * static_cast<double>(samples.size()) /
                               static_cast<double>(penalties));
    auto difference = [&](int i, int j, int di, int dj) {
      std::vector<double> row(columns, 0.0);
      row[static_cast<std::size_t>((i - di) * nr + j - dj)] = w;
      row[static_cast<std::size_t>(i * nr + j)] = -2.0 * w;
      row[static_cast<std::size_t>((i + di) * nr + j + dj)] = w;
      rows.insert(rows.end(), row.begin(), row.end());
    };
    if (w == 0.0) return;
    for (int i = 1; i + 1 < nz; ++i)
      for (int j = 0; j < nr; ++j) difference(i, j, 1, 0);
    for (int i = 0; i < nz; ++i)
      for (int j = 1; j + 1 < nr; ++j) difference(i, j, 0, 1);
  }
};

/// w·(Σ c_k φ_k − y) for one sample, with its exact Jacobian w·φ_k.
class SampleResidual final : public ceres::CostFunction {
 public:
  SampleResidual(const double* row, int columns, double weighted_target)
      : row_(row), columns_(columns), target_(weighted_target) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(columns);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* c = parameters[0];
    double sum = 0.0;
    for (int k = 0; k < columns_; ++k) sum += c[k] * row_[k];
    residuals[0] = sum - target_;
    if (jacobians != nullptr && jacobians[0] != nullptr)
      std::copy(row_, row_ + columns_, jacobians[0]);
    return true;
  }

 private:
  const double* row_;
  int columns_;
  double target_;
};

ceres::LossFunction* makeLoss(Loss loss, double scale) {
  switch (loss) {
    case Loss::None:
      return nullptr;
    case Loss::Huber:
      return new ceres::HuberLoss(scale);
    case Loss::Cauchy:
      return new ceres::CauchyLoss(scale);
    case Loss::SoftL1:
      return new ceres::SoftLOneLoss(scale);
  }
  return nullptr;
}

void requireEnoughSamples(const std::vector<FitSample>& samples, std::size_t coefficients,
                          Form form) {
  if (samples.size() < coefficients)
    throw std::invalid_argument("the fit has " + std::to_string(samples.size()) + " samples for " +
                                std::to_string(coefficients) + " coefficients" +
                                (form == Form::Spline ? "; use fewer intervals" : ""));
}

/// The first and last sample of every rack line (fixed z, φ) and height line (fixed r, φ)
/// among those kept get `weight`; grid values are exact, so they serve as keys.
void applyEdgeWeight(std::vector<FitSample>& samples, double weight) {
  std::map<std::pair<double, double>, std::pair<double, double>> rack_ends, height_ends;
  auto widen = [](std::pair<double, double>& ends, double x) {
    ends.first = std::min(ends.first, x);
    ends.second = std::max(ends.second, x);
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const FitSample& s : samples) {
    widen(rack_ends.try_emplace({s.z, s.phi}, inf, -inf).first->second, s.r);
    widen(height_ends.try_emplace({s.r, s.phi}, inf, -inf).first->second, s.z);
  }
  for (FitSample& s : samples) {
    const auto& r = rack_ends.at({s.z, s.phi});
    const auto& z = height_ends.at({s.r, s.phi});
    if (s.r == r.first || s.r == r.second || s.z == z.first || s.z == z.second) s.weight *= weight;
  }
}

void requireValidOptions(const FitOptions& options) {
  if (options.literal_correction && options.form != Form::Eq19)
    throw std::invalid_argument("the literal correction form belongs to eq19 only");
  if (options.loss != Loss::None && !(options.loss_scale > 0.0))
    throw std::invalid_argument("the loss scale must be a positive angle, got " +
                                fmt::format("{:g}", options.loss_scale) + " rad");
  if (!(options.edge_weight > 0.0) || !std::isfinite(options.edge_weight))
    throw std::invalid_argument("the edge weight must be positive, got " +
                                fmt::format("{:g}", options.edge_weight));
  if (!(options.r0 > 0.0)) throw std::invalid_argument("r0 must be a positive length");
  if (!(options.smoothing >= 0.0) || !std::isfinite(options.smoothing))
    throw std::invalid_argument("the bspline's smoothing must be zero or positive, got " +
                                fmt::format("{:g}", options.smoothing));
}

/// A coefficient file's ranges must contain the design position (z = r = φ = 0).
void requireZeroInside(const Range& range, const char* variable) {
  if (!(range.min <= 0.0 && 0.0 <= range.max))
    throw std::invalid_argument(
        std::string("the fitted samples' ") + variable + " range [" +
        fmt::format("{:g}", range.min) + ", " + fmt::format("{:g}", range.max) +
        "] does not contain 0, the design position; widen the sub-range to include it");
}

}  // namespace

const char* lossName(Loss loss) {
  return enumName(kLossNames, loss).data();
}

double sampleValue(const SweepPoint& point, Target target, Frame frame) {
  const CornerCharacteristics<double>& c = point.values;
  if (target == Target::Delta) return frame == Frame::Road ? c.delta_road : c.delta_chassis;
  if (target == Target::Gamma) return frame == Frame::Road ? c.gamma_road : c.gamma_chassis;
  if (frame != Frame::Chassis)
    throw std::invalid_argument(std::string("the wheel centre (") + targetName(target) +
                                ") is fitted in the chassis frame only");
  return c.wheel_centre[wheelCentreAxis(target)];
}

std::vector<FitSample> samplesFromSweep(const SweepResult& sweep, Side side, Target target,
                                        Frame frame, bool zero_roll_only) {
  const SweepGrid& g = sweep.grid;
  std::vector<FitSample> samples;
  samples.reserve(g.poseCount());
  for (int ir = 0; ir < g.rack.count; ++ir) {
    for (int iz = 0; iz < g.height.count; ++iz) {
      for (int iphi = 0; iphi < g.roll.count; ++iphi) {
        const SweepPoint& p = sweep.at(side, ir, iz, iphi);
        if (p.status != PoseStatus::Ok || (zero_roll_only && p.roll != 0.0)) continue;
        samples.push_back({p.height, p.rack, p.roll, sampleValue(p, target, frame), 1.0});
      }
    }
  }
  return samples;
}

std::vector<FitSample> selectSamples(const std::vector<FitSample>& samples,
                                     const FitOptions& options) {
  std::vector<FitSample> kept;
  kept.reserve(samples.size());
  for (const FitSample& s : samples) {
    if (options.z_range && !options.z_range->contains(s.z)) continue;
    if (options.r_range && !options.r_range->contains(s.r)) continue;
    if (options.phi_range && !options.phi_range->contains(s.phi)) continue;
    if (options.literal_correction && s.r < 0.0) continue;
    kept.push_back(s);
  }
  if (options.edge_weight != 1.0) applyEdgeWeight(kept, options.edge_weight);
  return kept;
}

FitResult fitSteeringFunction(const std::vector<FitSample>& all_samples,
                              const FitOptions& options) {
  requireValidOptions(options);
  const std::vector<FitSample> samples = selectSamples(all_samples, options);
  const Design design(samples, options);
  requireEnoughSamples(samples, design.columns, options.form);
  requireZeroInside(extent(samples, &FitSample::z), "z");
  requireZeroInside(extent(samples, &FitSample::r), "r");
  const std::vector<Monomial> monomials = options.form == Form::Spline
                                              ? std::vector<Monomial>{}
                                              : formMonomials(options.form, options.degrees);
  if (std::any_of(monomials.begin(), monomials.end(), [](const Monomial& m) { return m.phi > 0; }))
    requireZeroInside(extent(samples, &FitSample::phi), "phi");
  design.requireDetermined(options.form);

  std::vector<double> scaled(design.columns, 0.0);
  ceres::Problem problem;
  for (std::size_t i = 0; i < design.rowCount(); ++i) {
    // The smoothing rows after the samples aim at zero, and no robust loss applies to them.
    const bool sample = i < samples.size();
    problem.AddResidualBlock(
        new SampleResidual(design.row(i), static_cast<int>(design.columns),
                           sample ? samples[i].weight * samples[i].value : 0.0),
        sample ? makeLoss(options.loss, options.loss_scale) : nullptr, scaled.data());
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  // A huge initial trust region makes the first step the Gauss–Newton one, which for a
  // linear model is the exact solution; the loop then only confirms it.
  solver.initial_trust_region_radius = 1e16;
  // After that step nothing is left to gain but rounding noise, which Ceres would count as
  // failed steps under tolerances tighter than these.
  solver.max_num_iterations = 1000;  // robust losses iterate (IRLS-like): tens to hundreds
  solver.function_tolerance = 1e-13;
  solver.gradient_tolerance = 1e-16;
  solver.parameter_tolerance = 1e-13;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  FitResult result;
  result.solver.iterations = static_cast<int>(summary.iterations.size());
  result.solver.solve_seconds = summary.total_time_in_seconds;
  result.solver.converged = summary.termination_type == ceres::CONVERGENCE;
  result.solver.message = summary.message;
  if (!result.solver.converged)
    throw std::runtime_error("Ceres did not converge after " +
                             std::to_string(result.solver.iterations) +
                             " iterations: " + summary.message);
  for (double c : scaled)
    if (!std::isfinite(c)) throw std::runtime_error("the fit produced a non-finite coefficient");

  Correction correction;
  correction.r0 = options.r0;
  correction.literal = options.literal_correction;
  result.function =
      options.form == Form::Spline
          ? SteeringFunction(knotsOver(samples, options), design.unscale(scaled))
          : SteeringFunction(options.form, options.degrees, design.unscale(scaled), correction);
  result.function.z_range = extent(samples, &FitSample::z);
  result.function.r_range = extent(samples, &FitSample::r);
  if (result.function.dependsOnRoll()) result.function.phi_range = extent(samples, &FitSample::phi);

  result.statistics = statisticsOf(result.function, samples);
  result.scaling = design.scaling;
  return result;
}

FitStatistics statisticsOf(const SteeringFunction& function,
                           const std::vector<FitSample>& samples) {
  FitStatistics s;
  s.samples = samples.size();
  if (samples.empty()) return s;
  double mean = 0.0;
  for (const FitSample& x : samples) mean += x.value;
  mean /= static_cast<double>(samples.size());
  double residual_sq = 0.0, total_sq = 0.0;
  for (const FitSample& x : samples) {
    const double e = function.value(x.z, x.r, x.phi) - x.value;
    residual_sq += e * e;
    total_sq += (x.value - mean) * (x.value - mean);
    if (std::abs(e) > s.max_abs) {
      s.max_abs = std::abs(e);
      s.max_z = x.z;
      s.max_r = x.r;
      s.max_phi = x.phi;
    }
  }
  s.rms = std::sqrt(residual_sq / static_cast<double>(samples.size()));
  s.r_squared = total_sq > 0.0 ? 1.0 - residual_sq / total_sq : 1.0;
  return s;
}

std::vector<double> leastSquaresByQr(const std::vector<FitSample>& all_samples,
                                     const FitOptions& options) {
  const std::vector<FitSample> samples = selectSamples(all_samples, options);
  const Design design(samples, options);
  requireEnoughSamples(samples, design.columns, options.form);
  const Eigen::Index n = static_cast<Eigen::Index>(design.columns);
  const Eigen::Index m = static_cast<Eigen::Index>(design.rowCount());
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> a(
      design.rows.data(), m, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);  // the smoothing rows aim at zero
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(samples.size()); ++i)
    b[i] = samples[static_cast<std::size_t>(i)].weight * samples[static_cast<std::size_t>(i)].value;
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  return design.unscale(std::vector<double>(x.data(), x.data() + n));
}

}  // namespace steercal::fit
