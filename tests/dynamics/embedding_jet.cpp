#include "embedding_jet.hpp"

#include "steercal/dynamics/mbs/embedding_impl.hpp"

namespace steercal::dynamics {
template class EmbeddingModel<ceres::Jet<double, 2>>;
template class Embedding<ceres::Jet<double, 2>>;
}  // namespace steercal::dynamics
