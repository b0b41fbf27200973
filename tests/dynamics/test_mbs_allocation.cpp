// The right-hand side allocates nothing once its workspace has its sizes (issue 4): neither
// Eigen's heap (EIGEN_RUNTIME_NO_MALLOC, with eigen_assert made to throw) nor operator new.

#include <stdexcept>

struct EigenAllocation : std::runtime_error {
  using std::runtime_error::runtime_error;
};
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(condition) \
  if (!(condition)) throw EigenAllocation(#condition)

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "quarter_car.hpp"
#include "reference_car.hpp"
#include "steercal/dynamics/mbs/driven_joint.hpp"
#include "steercal/dynamics/mbs/integrators.hpp"

namespace {
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_news;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace steercal::dynamics {
namespace {

TEST(MbsAllocation, RightHandSideOfTheQuarterCarAllocatesNothing) {
  const QuarterCar car(steercal::testing::referenceCar());
  Embedding<double> system(car.model, {0});
  Eigen::VectorXd q(1), u(1), qdd;
  q << 0.05;
  u << 0.7;
  system.accelerations(q, u, 0.0, qdd);  // sizes the workspace
  // The counting operator new must be the one called: the executable's replaces the
  // library's, and also AddressSanitizer's (which then still sees the malloc and free).
  const long probe = g_news.load();
  ::operator delete(::operator new(16));
  ASSERT_EQ(g_news.load() - probe, 1) << "the counting operator new is not the one called";
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW(Eigen::VectorXd(64).setZero(), EigenAllocation)
      << "the allocation check itself must be live";
  const long before = g_news.load();
  try {
    for (int k = 0; k < 20; ++k) {
      q[0] = 0.05 + 1e-3 * k;  // new poses: the Newton solve runs too
      system.accelerations(q, u, 0.0, qdd);
    }
  } catch (const EigenAllocation& e) {
    Eigen::internal::set_is_malloc_allowed(true);
    FAIL() << "Eigen allocated inside the right-hand side: " << e.what();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0) << "operator new was called inside the right-hand side";
  EXPECT_GT(system.statistics().newton_iterations, 0);
}

TEST(MbsAllocation, Rk4StepsAllocateNothing) {
  const QuarterCar car(steercal::testing::referenceCar());
  Embedding<double> system(car.model, {0});
  Eigen::VectorXd q(1), u(1);
  q << 0.05;
  u << 0.7;
  IntegrationState state{0.0, q, u};
  IntegratorStatistics stats;
  StepWorkspace workspace;
  step(system, state, 1e-3, FixedStepMethod::RungeKutta4, stats, workspace);  // sizes the scratch
  Eigen::internal::set_is_malloc_allowed(false);
  const long before = g_news.load();
  try {
    for (int k = 0; k < 20; ++k)
      step(system, state, 1e-3, FixedStepMethod::RungeKutta4, stats, workspace);
  } catch (const EigenAllocation& e) {
    Eigen::internal::set_is_malloc_allowed(true);
    FAIL() << "Eigen allocated inside an RK4 step: " << e.what();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0);
  EXPECT_EQ(stats.steps, 21);
}

TEST(MbsAllocation, DrivenJointsAllocateNothing) {
  const Model model = wobblyPendulum();
  Embedding<double> system(model, {0});
  Eigen::VectorXd q(1), u(1), qdd;
  q << 0.3;
  u << 1.0;
  system.accelerations(q, u, 0.0, qdd);
  Eigen::internal::set_is_malloc_allowed(false);
  const long before = g_news.load();
  try {
    for (int k = 0; k < 10; ++k) system.accelerations(q, u, 0.0, qdd);
  } catch (const EigenAllocation& e) {
    Eigen::internal::set_is_malloc_allowed(true);
    FAIL() << "Eigen allocated with a driven joint: " << e.what();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0);
}

}  // namespace
}  // namespace steercal::dynamics
