#pragma once
// Embedding (docs/dynamics.md, paper eq. 11–18): the equations of motion reduced to the
// independent coordinates q_i. With q = [q_i; q_d] and B = [B_i B_d]:
//   q_d from Φ(q) = 0 by warm-started Newton (the paper's CALX and JACOBI),
//   q̇_d = B_d⁻¹(g − B_i q̇_i)                                         (CALDX),
//   B_di = [I; −B_d⁻¹B_i], γ_d = [0; B_d⁻¹γ],
//   [A] = B_diᵀ a B_di,  {R} = B_diᵀ(f − b q̇ − a γ_d),  [A] q̈_i = {R}  (CALDDX, Cholesky).
// No constraint drift by construction: every evaluation solves Φ = 0 and B q̇ = g.
// The independent set is named by the model builder. repartition() checks B_d's condition
// number (exact, in the 1-norm) and, when it is poor, re-chooses the set by full-pivoting
// LU of B (Wehage–Haug); the
// integrators call it between steps and carry the state over. A singular B_d inside an
// evaluation is an error, never a silent change of the state's meaning.
//
// Model, Data, State: the multibody Model is constant and may be shared between threads.
// An EmbeddingModel holds what is constant after set-up (the Model's reference, the
// options, the force elements, the decoupled coordinates); its evaluations are const and
// write only the EmbeddingData they are given (the partition, the workspace, the
// predictor, the statistics), so one EmbeddingModel serves several Data. An Embedding is
// the pair for one simulation, with the calls on its own Data as members. The State (t, q_i, q̇_i,
// z) is the caller's (IntegrationState), and the inputs u and z come with each evaluation
// (EvaluationInputs). The kernels (tree pass, Φ, B and γ, Kane's assembly) branch on the
// structure only (joint and constraint types, patterns), never on values of the state;
// Newton, the LU pivoting and repartition() are the driver code around them.

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "steercal/dynamics/mbs/constraints.hpp"
#include "steercal/dynamics/mbs/evaluation_inputs.hpp"
#include "steercal/dynamics/mbs/force_element.hpp"
#include "steercal/dynamics/mbs/kane.hpp"

namespace steercal::dynamics {

struct EmbeddingOptions {
  int max_newton_iterations = 20;
  double position_tolerance = 1e-12;  // max-norm of Φ
  // Re-partition between steps when 1/(‖B‖₁·‖B_d⁻¹‖₁) falls below this: B_d's condition
  // number measured against the whole Jacobian, so a B_d that is tiny next to B_i counts as
  // ill-conditioned even when it is well-conditioned on its own.
  double min_reciprocal_condition = 1e-6;
  // Inside an evaluation, B_d is singular (an error) when its smallest LU pivot is below
  // this fraction of B's largest entry.
  double singular_pivot_ratio = 1e-12;
};

struct EmbeddingStatistics {
  long evaluations = 0;
  long newton_iterations = 0;
  long repartitions = 0;
  double last_position_residual = 0.0;  // max-norm of Φ after the last solve
  double last_velocity_residual = 0.0;  // max-norm of B q̇ − g
};

/// The buffers of constraintMultipliers: Kane's full a and f, the dependent rows, and B_dᵀ's
/// LU. Sized by the first call and reused.
template <typename T>
struct MultiplierWorkspace {
  MatrixX<T> mass, b_d_transposed;
  VectorX<T> rhs, residual, residual_d;
  KaneScratch<T> scratch;
  Eigen::PartialPivLU<MatrixX<T>> lu;
};

/// Everything an Embedding's evaluations write: the per-evaluation workspace (sized on the
/// first evaluation, then reused, so the right-hand side allocates nothing), the motion of
/// the last evaluation (the warm start of the next), the Newton predictor, the statistics,
/// and the partition into independent and dependent coordinates. The partition lives here,
/// not in the constant Model: repartition() changes it between steps, and the integrator
/// carries the state over (integrators.hpp).
template <typename T>
struct EmbeddingData {
  // The partition, and what follows from it.
  std::vector<int> independent, dependent;
  std::vector<int> decoupled;  // positions of the decoupled coordinates in `independent`
  std::vector<unsigned char> decoupled_flags;  // per position in `independent` (empty: none)
  std::vector<int> coupled;                    // the other positions
  EmbeddingPattern pattern;
  std::vector<bool> newton_moving;  // per body: in a loop, and moved by q_d
  // The motion of the last evaluation.
  VectorX<T> q, qd;  // full coordinates and speeds
  std::vector<BodyMotion<T>> bodies;
  std::vector<BodyLoad<T>> loads;
  ConstraintValues<T> constraints;
  // Workspace of accelerations().
  Eigen::PartialPivLU<MatrixX<T>> lu;
  Eigen::LLT<MatrixX<T>> llt;
  KaneScratch<T> kane;
  MatrixX<T> bd, bi_g, dep_solution, dep_of_ind, reduced_mass, coupled_mass, inverse, identity,
      bd_inverse;
  VectorX<T> generalized, step_m, step_i, qd_dep, gamma_d, reduced_rhs, coupled_rhs, coupled_qdd,
      dep_time_rate;
  VectorX<T> state_rates;  // ẋ of the last evaluation, as long as its x
  // The Newton predictor's linearization (double only): valid after an evaluation, until
  // the partition changes.
  bool predictor_valid = false;
  double last_time = 0.0;
  double last_rcond = 1.0;  // B_d's reciprocal condition at the last repartition check
  EmbeddingStatistics statistics;
};

/// The constant part of an embedding, its Model in the Pinocchio sense: the multibody Model,
/// the options, the force elements and the decoupled coordinates, set up once and then
/// only read. Every evaluation is a const member that writes only the EmbeddingData it is
/// given, so one EmbeddingModel serves any number of Data, on any number of threads.
template <typename T>
class EmbeddingModel {
 public:
  explicit EmbeddingModel(const Model& model, EmbeddingOptions options = {});

  /// Set-up: applied forces (springs, dampers, tyres, drives), evaluated in the order added.
  void addForceElement(std::shared_ptr<const ForceElement<T>> element) {
    elements_.push_back(std::move(element));
  }
  /// Set-up: independent coordinates whose equations are solved separately (Model 3's wheel
  /// spins, paper §3): their coupling terms in [A] are dropped, so each is a 1×1 equation.
  /// A Data made before this call needs locateDecoupled().
  void setDecoupled(std::vector<int> coordinates);

  const Model& model() const { return model_; }
  const EmbeddingOptions& options() const { return options_; }
  const ForceElements<T>& forceElements() const { return elements_; }

  /// A Data for this model with the given independent set, its motion at q = 0. Throws
  /// std::invalid_argument if the set does not match the degrees of freedom, or leaves a
  /// decoupled coordinate out.
  EmbeddingData<T> makeData(std::vector<int> independent) const;

  /// Solves q_d with q_i held, from data.q as the warm start, and updates every body's
  /// motion. Throws std::runtime_error with the residual if Newton fails.
  void solvePositions(EmbeddingData<T>& data, double t, const EvaluationInputs& inputs = {}) const;

  /// q̈_i for independent coordinates and speeds (q_i, q̇_i) at time t and the given inputs,
  /// into `qdd`. Once the Data's workspace has its sizes (after the first call), this
  /// allocates nothing unless a force element does.
  void accelerations(EmbeddingData<T>& data, const VectorX<T>& q_independent,
                     const VectorX<T>& qd_independent, double t, VectorX<T>& qdd,
                     const EvaluationInputs& inputs = {}) const;

  /// Between steps, at the coordinates of the Data's last evaluation: if B_d's reciprocal
  /// condition is below the option's threshold, re-choose the independent set as the
  /// non-pivot columns of a full-pivoting LU of B. Returns true when the set changed (the
  /// caller re-reads its state).
  bool repartition(EmbeddingData<T>& data, double t, const EvaluationInputs& inputs = {}) const;

  /// The elements' stored energy at the motion of the Data's last evaluation.
  double potentialEnergy(const EmbeddingData<T>& data, double t,
                         const EvaluationInputs& inputs = {}) const;
  /// All of q̈ from the independent accelerations of the Data's last evaluation:
  /// q̈ = B_di·q̈_i + γ_d (paper eq. 14).
  void fullAccelerations(const EmbeddingData<T>& data, const VectorX<T>& qdd_independent,
                         VectorX<T>& out) const;
  /// Kane's a and f − b q̇ in all n coordinates at the Data's last motion and loads (the
  /// embedded equations are assembled without them; for inspection and checks, allocating).
  std::pair<MatrixX<T>, VectorX<T>> fullKane(const EmbeddingData<T>& data) const;
  /// The constraint multipliers λ at the Data's last evaluation, given all of q̈: with
  /// a·q̈ = f − b q̇ + Bᵀλ, from the dependent coordinates' rows, B_dᵀ·λ = a_d·q̈ − (f − b q̇)_d.
  /// Constraint k's generalized force is B_kᵀ·λ_k; a driving constraint's λ is the drive's
  /// force on its coordinate. For outputs (allocating).
  VectorX<T> constraintMultipliers(const EmbeddingData<T>& data, const VectorX<T>& qdd) const;
  /// The same into `lambda`, in a workspace that, once sized by a first call, makes later
  /// calls allocate nothing (a real-time loop's outputs).
  void constraintMultipliers(const EmbeddingData<T>& data, const VectorX<T>& qdd,
                             MultiplierWorkspace<T>& workspace, VectorX<T>& lambda) const;

  /// Positions of the decoupled coordinates in the Data's independent set; each must be in
  /// it.
  void locateDecoupled(EmbeddingData<T>& data) const;

 private:
  /// Newton for q_d on the bodies of the constraint loops only (the others do not enter Φ).
  void solveLoopPositions(EmbeddingData<T>& data, double t, ValueView u) const;
  /// The motion of the bodies flagged in `which` (per body), in tree order.
  void updateBodyMotions(EmbeddingData<T>& data, const std::vector<bool>& which, ValueView u) const;
  static double maxAbs(const VectorX<T>& v);
  static double scalarOf(const T& x) { return scalarValue(x); }
  /// out = the given columns of b, copied without Eigen's index views (which copy the
  /// index list, an allocation).
  static void gatherColumns(const MatrixX<T>& b, const std::vector<int>& columns, MatrixX<T>& out);
  /// [A] q̈_i = {R}. With decoupled coordinates (Model 3, paper §3), [A] has only their
  /// diagonal (the assembly leaves the coupling out): each is a 1×1 equation, and the rest
  /// is one smaller system.
  void solveReduced(EmbeddingData<T>& data, VectorX<T>& qdd) const;
  void solveSpd(EmbeddingData<T>& data, const MatrixX<T>& a, const VectorX<T>& b,
                VectorX<T>& x) const;
  /// out = A⁻¹ rhs with a factored A. Eigen's triangular solvers skip right-hand-side
  /// entries that compare equal to zero, and a Jet compares by its value alone, so a Jet
  /// entry with a zero value but a nonzero derivative would be skipped. For dual numbers
  /// the solve therefore goes through the explicit inverse (the identity's zeros are true
  /// zeros); for double it is the plain allocation-free solve.
  template <typename Decomposition, typename Rhs, typename Out>
  void solveInto(EmbeddingData<T>& data, const Decomposition& d, const Rhs& rhs, Out& out) const;
  void setPartition(EmbeddingData<T>& data, std::vector<int> independent) const;
  /// A cheap, allocation-free conditioning measure of the factored B_d: its smallest LU
  /// pivot against the largest entry of B, on the real parts (any scalar type).
  double pivotRatio(const EmbeddingData<T>& data) const;
  void factorDependent(EmbeddingData<T>& data, double t) const;
  /// 1/(‖B‖₁·‖B_d⁻¹‖₁) of the factored B_d, on the real parts, exactly (B_d is small, and
  /// this runs once per step, not per evaluation). Allocation-free once sized.
  double reciprocalCondition(EmbeddingData<T>& data) const;

  const Model& model_;
  EmbeddingOptions options_;
  std::vector<int> decoupled_coordinates_;  // as given, indices in q
  std::vector<bool> in_loop_;               // per body: enters the constraint equations
  ForceElements<T> elements_;
};

/// One simulation's embedding: an EmbeddingModel and the one EmbeddingData it evaluates
/// into, with the EmbeddingModel's calls on that Data as members. Several simulations of
/// one model on one thread each share the Model (one Embedding per run); code that wants
/// several Data on one EmbeddingModel uses the two directly.
template <typename T>
class Embedding {
 public:
  Embedding(const Model& model, std::vector<int> independent, EmbeddingOptions options = {})
      : model_(model, options), data_(model_.makeData(std::move(independent))) {}

  void addForceElement(std::shared_ptr<const ForceElement<T>> element) {
    model_.addForceElement(std::move(element));
  }
  void setDecoupled(const std::vector<int>& coordinates) {
    model_.setDecoupled(coordinates);
    model_.locateDecoupled(data_);
  }
  /// Sets the full coordinates (the warm start for q_d, and q_i itself).
  void setCoordinates(const VectorX<T>& q) {
    data_.q = q;
    data_.predictor_valid = false;
  }

  void solvePositions(double t, const EvaluationInputs& inputs = {}) {
    model_.solvePositions(data_, t, inputs);
  }
  void accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent, double t,
                     VectorX<T>& qdd, const EvaluationInputs& inputs = {}) {
    model_.accelerations(data_, q_independent, qd_independent, t, qdd, inputs);
  }
  VectorX<T> accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent,
                           double t, const EvaluationInputs& inputs = {}) {
    VectorX<T> qdd;
    accelerations(q_independent, qd_independent, t, qdd, inputs);
    return qdd;
  }
  bool repartition(double t, const EvaluationInputs& inputs = {}) {
    return model_.repartition(data_, t, inputs);
  }
  double potentialEnergy(double t, const EvaluationInputs& inputs = {}) const {
    return model_.potentialEnergy(data_, t, inputs);
  }
  void fullAccelerations(const VectorX<T>& qdd_independent, VectorX<T>& out) const {
    model_.fullAccelerations(data_, qdd_independent, out);
  }
  VectorX<T> constraintMultipliers(const VectorX<T>& qdd) const {
    return model_.constraintMultipliers(data_, qdd);
  }
  void constraintMultipliers(const VectorX<T>& qdd, MultiplierWorkspace<T>& workspace,
                             VectorX<T>& lambda) const {
    model_.constraintMultipliers(data_, qdd, workspace, lambda);
  }
  MatrixX<T> massMatrix() const { return model_.fullKane(data_).first; }
  VectorX<T> kaneRightHandSide() const { return model_.fullKane(data_).second; }

  const EmbeddingModel<T>& embeddingModel() const { return model_; }
  const EmbeddingData<T>& data() const { return data_; }
  const Model& model() const { return model_.model(); }
  const ForceElements<T>& forceElements() const { return model_.forceElements(); }
  const std::vector<int>& independent() const { return data_.independent; }
  const std::vector<int>& dependent() const { return data_.dependent; }
  const EmbeddingStatistics& statistics() const { return data_.statistics; }
  const VectorX<T>& coordinates() const { return data_.q; }
  const VectorX<T>& speeds() const { return data_.qd; }
  const std::vector<BodyMotion<T>>& bodies() const { return data_.bodies; }
  /// [A] of the last evaluation, in the independent set's order, with the decoupled
  /// coordinates' coupling terms dropped.
  const MatrixX<T>& reducedMassMatrix() const { return data_.reduced_mass; }
  /// {R} of the last evaluation: the generalized forces on the independent coordinates
  /// (zero at a static equilibrium, with q̇ = 0).
  const VectorX<T>& reducedRightHandSide() const { return data_.reduced_rhs; }
  /// ẋ of the last evaluation: the rates its force elements wrote for the states x.
  const VectorX<T>& stateRates() const { return data_.state_rates; }
  const ConstraintValues<T>& constraintValues() const { return data_.constraints; }
  /// B_d's reciprocal condition (see EmbeddingOptions) at the last repartition check.
  double lastReciprocalCondition() const { return data_.last_rcond; }

 private:
  EmbeddingModel<T> model_;
  EmbeddingData<T> data_;
};

// Instantiated in src/embedding_double.cpp.
extern template class EmbeddingModel<double>;
extern template class Embedding<double>;

}  // namespace steercal::dynamics
