#include "steercal/dynamics/mbs/embedding_pattern.hpp"

#include <algorithm>
#include <functional>
#include <set>

namespace steercal::dynamics {
namespace {

/// The coordinates that move bodies a and b together rigidly: those of their nearest common
/// ancestor's support, less any driven input of a body between that ancestor and a or b
/// (which would also move a or b relative to it). Empty if either is the ground.
std::vector<int> commonRigidCoordinates(const Model& model, int a, int b) {
  if (a == kGround || b == kGround) return {};
  auto chain = [&](int body) {
    std::vector<int> up;
    for (; body != kGround; body = model.bodies()[static_cast<std::size_t>(body)].joint.parent)
      up.push_back(body);
    return up;
  };
  const std::vector<int> up_a = chain(a), up_b = chain(b);
  const auto common = std::find_first_of(up_a.begin(), up_a.end(), up_b.begin(), up_b.end());
  if (common == up_a.end()) return {};
  std::set<int> moving;  // driven inputs below the common ancestor
  for (const std::vector<int>* up : {&up_a, &up_b})
    for (int body : *up) {
      if (body == *common) break;
      const std::vector<int>& inputs =
          model.bodies()[static_cast<std::size_t>(body)].joint.driven_inputs;
      moving.insert(inputs.begin(), inputs.end());
    }
  std::vector<int> rigid;
  for (int c : model.bodies()[static_cast<std::size_t>(*common)].support)
    if (moving.count(c) == 0) rigid.push_back(c);
  return rigid;
}

/// The coordinates each motion constraint equation can depend on, one entry per equation.
/// The geometric constraints relate two bodies' points and axes, so they are invariant
/// under a rigid motion of both: the coordinates that move the two together drop out (a
/// vehicle's rear links do not depend on the chassis pose), and E gets no columns there.
std::vector<std::vector<int>> equationPatterns(const Model& model) {
  std::vector<std::vector<int>> rows;
  auto supportOf = [&](int body) {
    return body == kGround ? std::vector<int>{}
                           : model.bodies()[static_cast<std::size_t>(body)].support;
  };
  for (const Constraint& c : model.constraints()) {
    if (c.assemblyOnly()) continue;
    std::vector<int> pattern;
    switch (c.type) {
      case ConstraintType::Gear:
        pattern = {c.coordinate, c.other};
        break;
      case ConstraintType::Driving:
        pattern = {c.coordinate};
        break;
      default: {
        pattern = supportOf(c.a.body);
        const std::vector<int> b = supportOf(c.b.body);
        pattern.insert(pattern.end(), b.begin(), b.end());
        const std::vector<int> rigid = commonRigidCoordinates(model, c.a.body, c.b.body);
        std::erase_if(pattern, [&](int q) {
          return std::find(rigid.begin(), rigid.end(), q) != rigid.end();
        });
      }
    }
    std::sort(pattern.begin(), pattern.end());
    pattern.erase(std::unique(pattern.begin(), pattern.end()), pattern.end());
    for (int k = 0; k < c.equationCount(); ++k) rows.push_back(pattern);
  }
  return rows;
}

}  // namespace

EmbeddingPattern embeddingPattern(const Model& model, const std::vector<int>& independent,
                                  const std::vector<int>& dependent) {
  const int n = model.coordinateCount();
  std::vector<int> independent_position(static_cast<std::size_t>(n), -1),
      dependent_position(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < independent.size(); ++k)
    independent_position[static_cast<std::size_t>(independent[k])] = static_cast<int>(k);
  for (std::size_t k = 0; k < dependent.size(); ++k)
    dependent_position[static_cast<std::size_t>(dependent[k])] = static_cast<int>(k);
  const std::vector<std::vector<int>> rows = equationPatterns(model);
  const std::size_t m = dependent.size();

  // A matching of dependent positions to equations (Kuhn's augmenting paths; the systems
  // are small).
  std::vector<int> row_of(m, -1), dependent_of(rows.size(), -1);
  std::vector<std::vector<int>> candidates(m);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int c : rows[r])
      if (dependent_position[static_cast<std::size_t>(c)] >= 0)
        candidates[static_cast<std::size_t>(dependent_position[static_cast<std::size_t>(c)])]
            .push_back(static_cast<int>(r));
  std::function<bool(int, std::vector<bool>&)> augment = [&](int d, std::vector<bool>& seen) {
    for (int r : candidates[static_cast<std::size_t>(d)]) {
      if (seen[static_cast<std::size_t>(r)]) continue;
      seen[static_cast<std::size_t>(r)] = true;
      if (dependent_of[static_cast<std::size_t>(r)] < 0 ||
          augment(dependent_of[static_cast<std::size_t>(r)], seen)) {
        dependent_of[static_cast<std::size_t>(r)] = d;
        row_of[static_cast<std::size_t>(d)] = r;
        return true;
      }
    }
    return false;
  };
  bool matched = rows.size() == m;
  for (std::size_t d = 0; matched && d < m; ++d) {
    std::vector<bool> seen(rows.size(), false);
    matched = augment(static_cast<int>(d), seen);
  }

  EmbeddingPattern pattern;
  std::vector<std::set<int>> e_columns(m);
  if (!matched) {
    for (auto& row : e_columns)
      for (std::size_t k = 0; k < independent.size(); ++k) row.insert(static_cast<int>(k));
  } else {
    // x_d reaches y_r (the independent coordinates of its row) and the x_d' of its row; the
    // closure is a fixed point of a monotone update over a finite set.
    for (std::size_t d = 0; d < m; ++d)
      for (int c : rows[static_cast<std::size_t>(row_of[d])])
        if (independent_position[static_cast<std::size_t>(c)] >= 0)
          e_columns[d].insert(independent_position[static_cast<std::size_t>(c)]);
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t d = 0; d < m; ++d)
        for (int c : rows[static_cast<std::size_t>(row_of[d])]) {
          const int other = dependent_position[static_cast<std::size_t>(c)];
          if (other < 0 || other == static_cast<int>(d)) continue;
          const std::size_t before = e_columns[d].size();
          e_columns[d].insert(e_columns[static_cast<std::size_t>(other)].begin(),
                              e_columns[static_cast<std::size_t>(other)].end());
          changed = changed || e_columns[d].size() != before;
        }
    }
  }
  std::set<int> active;
  for (const auto& row : e_columns) {
    pattern.e_columns.emplace_back(row.begin(), row.end());
    active.insert(row.begin(), row.end());
  }
  pattern.e_active_columns.assign(active.begin(), active.end());

  for (const Body& body : model.bodies()) {
    EmbeddedBodyColumns columns;
    std::set<int> reduced;
    for (int c : body.support) {
      const int i = independent_position[static_cast<std::size_t>(c)];
      if (i >= 0) {
        reduced.insert(i);
      } else {
        const int d = dependent_position[static_cast<std::size_t>(c)];
        columns.dependent.push_back(c);
        columns.dependent_row.push_back(d);
        reduced.insert(pattern.e_columns[static_cast<std::size_t>(d)].begin(),
                       pattern.e_columns[static_cast<std::size_t>(d)].end());
      }
    }
    columns.columns.assign(reduced.begin(), reduced.end());
    columns.correction_offset.push_back(0);
    for (int i : columns.columns) {
      const int c = independent[static_cast<std::size_t>(i)];
      columns.source.push_back(
          std::binary_search(body.support.begin(), body.support.end(), c) ? c : -1);
      for (std::size_t t = 0; t < columns.dependent.size(); ++t) {
        const std::vector<int>& row =
            pattern.e_columns[static_cast<std::size_t>(columns.dependent_row[t])];
        if (std::binary_search(row.begin(), row.end(), i))
          columns.correction_slot.push_back(static_cast<int>(t));
      }
      columns.correction_offset.push_back(static_cast<int>(columns.correction_slot.size()));
    }
    pattern.bodies.push_back(std::move(columns));
  }

  // Folding: each of the parent's columns must be carried rigidly into the body.
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const Body& body = model.bodies()[k];
    EmbeddedBodyColumns& columns = pattern.bodies[k];
    columns.own.assign(columns.columns.size(), 1);
    if (body.joint.parent == kGround) continue;
    const EmbeddedBodyColumns& parent = pattern.bodies[static_cast<std::size_t>(body.joint.parent)];
    const std::vector<int>& parent_support =
        model.bodies()[static_cast<std::size_t>(body.joint.parent)].support;
    std::set<int>
        moved;  // coordinates whose columns this body changes: its own and its driven inputs
    for (int c = body.first_coordinate;
         c < body.first_coordinate + jointCoordinateCount(body.joint.type); ++c)
      moved.insert(c);
    moved.insert(body.joint.driven_inputs.begin(), body.joint.driven_inputs.end());
    std::set<int> touched;  // independent positions changed in this body
    for (int c : moved)
      if (independent_position[static_cast<std::size_t>(c)] >= 0)
        touched.insert(independent_position[static_cast<std::size_t>(c)]);
    for (std::size_t t = 0; t < columns.dependent.size(); ++t) {
      const int d = columns.dependent[t];
      const bool inherited = std::binary_search(parent_support.begin(), parent_support.end(), d);
      if (!inherited || moved.count(d) > 0) {
        const std::vector<int>& row =
            pattern.e_columns[static_cast<std::size_t>(columns.dependent_row[t])];
        touched.insert(row.begin(), row.end());
      }
    }
    columns.folds_into_parent = std::none_of(parent.columns.begin(), parent.columns.end(),
                                             [&](int c) { return touched.count(c) > 0; });
    if (!columns.folds_into_parent) continue;
    for (std::size_t i = 0; i < columns.columns.size(); ++i)
      columns.own[i] =
          std::binary_search(parent.columns.begin(), parent.columns.end(), columns.columns[i]) ? 0
                                                                                               : 1;
  }
  return pattern;
}

}  // namespace steercal::dynamics
