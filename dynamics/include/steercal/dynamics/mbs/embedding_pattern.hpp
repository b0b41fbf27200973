#pragma once
// Which independent coordinates each body's motion depends on once the dependent ones are
// embedded (docs/dynamics.md, paper eq. 11–18). With q̇ = B_di·q̇_i + g_d and B_di = [I; −E],
// E = B_d⁻¹B_i, a body's partial velocities in the independent speeds are
//   Ṽ_k = V_k,I − V_k,D·E,
// and they are nonzero only on the body's independent support and on E's rows for its
// dependent support. E's structural pattern follows from B's: match each dependent
// coordinate to a constraint row that contains it, then x_d = B_d⁻¹y is, row by row,
// x_d = (y_r − Σ B_rd'·x_d') / B_rd, so x_d reaches y_r and every x_d' of its row (closed
// transitively). The pattern is structural, so it holds at every pose.
//
// Kane's assembly then runs on the reduced columns directly (assembleEmbeddedKane), which
// replaces the full a and its reduction B_diᵀ·a·B_di by sums over smaller supports, with
// rigidly carried bodies folded into composites.

#include <vector>

#include "steercal/dynamics/mbs/model.hpp"

namespace steercal::dynamics {

/// One body's columns after embedding.
struct EmbeddedBodyColumns {
  std::vector<int> columns;  // positions in the independent set where Ṽ, W̃ can be nonzero, sorted
  std::vector<int>
      source;  // per column: the coordinate in q whose V, W column it starts from, or −1
  std::vector<int> dependent;      // the body's dependent support coordinates (indices in q)
  std::vector<int> dependent_row;  // their positions in the dependent set (rows of E)
  /// Whether every column of the parent's is, in this body, the parent's column carried
  /// rigidly (no joint coordinate or driven input of this body, and no row of E that only
  /// this body adds, touches it). Then this body's inertia can join the parent's as a
  /// composite for those columns (as in the composite-rigid-body algorithm), and the body
  /// itself only contributes the entries of its own columns.
  bool folds_into_parent = false;
  std::vector<unsigned char>
      own;  // per column: 1 if not one of the parent's (all 1 if it does not fold)
  /// Per column i, the dependent slots t (into `dependent`) whose row of E can be nonzero at
  /// that column: correction_slot[correction_offset[i] .. correction_offset[i + 1]).
  std::vector<int> correction_offset, correction_slot;
};

struct EmbeddingPattern {
  /// Per dependent position: the independent positions where E's row can be nonzero, sorted.
  std::vector<std::vector<int>> e_columns;
  /// Their union: the columns of E that can be nonzero at all (B_i's structurally nonzero
  /// columns), sorted.
  std::vector<int> e_active_columns;
  std::vector<EmbeddedBodyColumns> bodies;  // one per body
};

/// The pattern for a partition of the model's coordinates. A structurally singular B_d
/// (no matching) gets full rows of E, which is always safe.
EmbeddingPattern embeddingPattern(const Model& model, const std::vector<int>& independent,
                                  const std::vector<int>& dependent);

}  // namespace steercal::dynamics
