// The double-precision embedding, instantiated once in its own small translation unit: the
// compiler then inlines the kinematics, constraint and Kane templates into it the same way
// wherever it is used (a large including file can otherwise exhaust the inliner's growth
// budget and leave them as calls, which measured 25 % slower for Model 4).
#include "steercal/dynamics/mbs/embedding_impl.hpp"

namespace steercal::dynamics {
template class EmbeddingModel<double>;
template class Embedding<double>;
}  // namespace steercal::dynamics
