#pragma once
// The dual-number embedding the derivative tests use, compiled once in embedding_jet.cpp
// rather than in every test file that uses it (it costs most of a minute of compile time).
// One dual type, Jet<double, 2>, serves every such test: a test that needs one derivative
// leaves the second part zero.

#include <ceres/jet.h>

#include "steercal/dynamics/mbs/embedding.hpp"

namespace steercal::dynamics {
extern template class EmbeddingModel<ceres::Jet<double, 2>>;
extern template class Embedding<ceres::Jet<double, 2>>;
}  // namespace steercal::dynamics
