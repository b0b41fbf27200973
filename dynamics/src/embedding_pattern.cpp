#include "steercal/dynamics/mbs/embedding_pattern.hpp"

#include <algorithm>
#include <functional>
#include <set>

namespace steercal::dynamics {
namespace {

/// The coordinates each motion constraint equation can depend on, one entry per equation.
std::vector<std::vector<int>> equationPatterns(const Model& model) {
  std::vector<std::vector<int>> rows;
  auto supportOf = [&](int body) {
    return body == kGround ? std::vector<int>{} : model.bodies()[static_cast<std::size_t>(body)].support;
  };
  for (const Constraint& c : model.constraints()) {
    if (c.assemblyOnly()) continue;
    std::vector<int> pattern;
    switch (c.type) {
      case ConstraintType::Gear: pattern = {c.coordinate, c.other}; break;
      case ConstraintType::Driving: pattern = {c.coordinate}; break;
      default: {
        pattern = supportOf(c.a.body);
        const std::vector<int> b = supportOf(c.b.body);
        pattern.insert(pattern.end(), b.begin(), b.end());
      }
    }
    std::sort(pattern.begin(), pattern.end());
    pattern.erase(std::unique(pattern.begin(), pattern.end()), pattern.end());
    for (int k = 0; k < c.equationCount(); ++k) rows.push_back(pattern);
  }
  return rows;
}

}  // namespace

EmbeddingPattern embeddingPattern(const Model& model, const std::vector<int>& independent, const std::vector<int>& dependent) {
  const int n = model.coordinateCount();
  std::vector<int> independent_position(static_cast<std::size_t>(n), -1), dependent_position(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < independent.size(); ++k) independent_position[static_cast<std::size_t>(independent[k])] = static_cast<int>(k);
  for (std::size_t k = 0; k < dependent.size(); ++k) dependent_position[static_cast<std::size_t>(dependent[k])] = static_cast<int>(k);
  const std::vector<std::vector<int>> rows = equationPatterns(model);
  const std::size_t m = dependent.size();

  // A matching of dependent positions to equations (Kuhn's augmenting paths; the systems
  // are small).
  std::vector<int> row_of(m, -1), dependent_of(rows.size(), -1);
  std::vector<std::vector<int>> candidates(m);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int c : rows[r])
      if (dependent_position[static_cast<std::size_t>(c)] >= 0)
        candidates[static_cast<std::size_t>(dependent_position[static_cast<std::size_t>(c)])].push_back(static_cast<int>(r));
  std::function<bool(int, std::vector<bool>&)> augment = [&](int d, std::vector<bool>& seen) {
    for (int r : candidates[static_cast<std::size_t>(d)]) {
      if (seen[static_cast<std::size_t>(r)]) continue;
      seen[static_cast<std::size_t>(r)] = true;
      if (dependent_of[static_cast<std::size_t>(r)] < 0 || augment(dependent_of[static_cast<std::size_t>(r)], seen)) {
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
        if (independent_position[static_cast<std::size_t>(c)] >= 0) e_columns[d].insert(independent_position[static_cast<std::size_t>(c)]);
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t d = 0; d < m; ++d)
        for (int c : rows[static_cast<std::size_t>(row_of[d])]) {
          const int other = dependent_position[static_cast<std::size_t>(c)];
          if (other < 0 || other == static_cast<int>(d)) continue;
          const std::size_t before = e_columns[d].size();
          e_columns[d].insert(e_columns[static_cast<std::size_t>(other)].begin(), e_columns[static_cast<std::size_t>(other)].end());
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
        reduced.insert(pattern.e_columns[static_cast<std::size_t>(d)].begin(), pattern.e_columns[static_cast<std::size_t>(d)].end());
      }
    }
    columns.columns.assign(reduced.begin(), reduced.end());
    for (int i : columns.columns) {
      const int c = independent[static_cast<std::size_t>(i)];
      columns.source.push_back(std::binary_search(body.support.begin(), body.support.end(), c) ? c : -1);
    }
    pattern.bodies.push_back(std::move(columns));
  }
  return pattern;
}

}  // namespace steercal::dynamics
