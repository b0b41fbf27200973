#pragma once
// The dual-number embeddings the derivative tests use, compiled once in embedding_jet.cpp
// rather than in every test file that uses them (each costs a minute of compile time).

#include <ceres/jet.h>

#include "steercal/dynamics/mbs/embedding.hpp"

namespace steercal::dynamics {
extern template class Embedding<ceres::Jet<double, 1>>;
extern template class Embedding<ceres::Jet<double, 2>>;
}  // namespace steercal::dynamics
