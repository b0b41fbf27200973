// LiveVehicle::step allocates nothing once the vehicle is built (live_vehicle.hpp): every
// heap allocation of the process goes through malloc (operator new and Eigen's alike), and
// this executable's malloc counts them while a window is open.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "live_maneuver.hpp"
#include "steercal/realtime/live_vehicle.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// glibc's own entry points, which these forward to. The sanitizers bring their own malloc,
// so there the tests are skipped.
#ifndef STEERCAL_SANITIZED
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_memalign(alignment, size);
}
}
#endif

namespace steercal::realtime {
namespace {

long allocationsInSteps(const std::string& input, double amplitude) {
  LiveVehicle car(testing::kReference,
                  testing::liveManeuver(std::filesystem::temp_directory_path(), 2.0,
                                        "live_allocation_" + input, input),
                  {});
  DriverControls c;
  std::vector<double> channels(LiveVehicle::channelNames().size());
  for (int k = 0; k < 20; ++k) car.step(c);  // the workspaces take their sizes
  // The counting malloc must be the one called.
  g_allocations = 0;
  g_counting = true;
  std::free(std::malloc(16));
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 1) << "the counting malloc is not the one called";
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 500; ++k) {
    c.steering = amplitude * std::sin(0.02 * k);
    c.throttle = k < 250 ? 0.4 : 0.0;
    c.brake = k < 250 ? 0.0 : 0.3;
    car.step(c);
    car.channels(channels.data());
  }
  g_counting = false;
  EXPECT_GT(car.outputs().time_s, 0.5);
  return g_allocations.load();
}

TEST(LiveVehicleAllocation, StepsAllocateNothingInAngleMode) {
#ifdef STEERCAL_SANITIZED
  GTEST_SKIP() << "the sanitizers replace malloc";
#endif
  EXPECT_EQ(allocationsInSteps("steering_wheel", 0.5), 0);
}

TEST(LiveVehicleAllocation, StepsAllocateNothingInTorqueMode) {
#ifdef STEERCAL_SANITIZED
  GTEST_SKIP() << "the sanitizers replace malloc";
#endif
  EXPECT_EQ(allocationsInSteps("steering_wheel_torque", 3.0), 0);
}

}  // namespace
}  // namespace steercal::realtime
