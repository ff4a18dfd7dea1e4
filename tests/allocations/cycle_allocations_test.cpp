// The control cycle allocates nothing on the heap: 1000 cycles of HRP-2's controller, towards the
// floor and towards chest height, under speed control, and with a locked joint in either leg (the
// held leg's general closure and its fallbacks), with the motion metrics recorded as an evaluation does, counted by a malloc that counts and hands the
// work to glibc's own allocator. Eigen's dynamic matrices take their memory from malloc and
// operator new takes its from malloc too, so this sees both. A program of its own, so that nothing
// else runs on the counting allocator. AddressSanitizer replaces malloc itself: under it the
// counter is not installed and the tests skip.
#include <jointly/core/controller.hpp>
#include <jointly/fitness/metrics.hpp>
#include <jointly/robots/robot.hpp>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstddef>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define JOINTLY_COUNTS_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define JOINTLY_COUNTS_ALLOCATIONS 0
#endif
#endif
#ifndef JOINTLY_COUNTS_ALLOCATIONS
#define JOINTLY_COUNTS_ALLOCATIONS 1
#endif

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
}  // namespace

#if JOINTLY_COUNTS_ALLOCATIONS
// glibc's allocator under its own names.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
void count() {
  if (counting) ++allocations;
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) noexcept {
  count();
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : ENOMEM;
}
}
#endif

namespace jointly {
namespace {

// Heap allocations made by `work` on this thread.
template <class Work>
long allocations_during(Work work) {
  allocations = 0;
  counting = true;
  work();
  counting = false;
  return allocations;
}

struct Case {
  std::string name;
  Vec3 target;
  std::vector<std::string> locked;
  bool speed_control = false;
  bool self_collision = false;
  std::vector<Shape> obstacles = {};
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class CycleAllocations : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    if (!JOINTLY_COUNTS_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer replaces malloc: allocations not counted";
  }
};

// Where the sanity check's allocations escape to, so that the optimiser may not elide them (a
// Release build with LTO drops an unused new/delete pair).
void* volatile escaped = nullptr;

TEST(CountingAllocator, SeesOperatorNewAndEigen) {
  if (!JOINTLY_COUNTS_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer replaces malloc: allocations not counted";
  EXPECT_GE(allocations_during([] {
              auto v = std::make_unique<std::vector<int>>(100);
              escaped = v.get();
              escaped = v->data();
            }),
            2);
  EXPECT_GE(allocations_during([] {
              Eigen::VectorXd v = Eigen::VectorXd::Ones(50);
              v *= 2;
              escaped = v.data();
            }),
            1);
}

TEST_P(CycleAllocations, NoneIn1000Cycles) {
  const Case& c = GetParam();
  const Robot robot = load_robot("hrp2");
  const Eigen::VectorXd& q0 = posture(robot, robot.start_posture);
  Controller controller = stance_controller(robot, q0, robot.default_gains, joint_indices(robot, c.locked, "test"));
  controller.clearance.self_collision = c.self_collision;
  CycleState state = make_cycle_state(robot.model, q0);
  state.clearance.obstacles = c.obstacles;
  state.speed.active = c.speed_control;
  state.speed.mode = SpeedProfile::Mode::distributed;
  state.speed.desired = 0.1;
  MetricsRecorder recorder(robot.model, controller.period, point_task(c.target));
  auto cycle = [&] {
    sense(robot.model, controller, c.target, state);
    adapt_speed(controller, state);
    recorder.observe(state);
    step(robot.model, controller, state);
  };
  cycle();  // the first sense sizes the holds' error list, the first observe the recorder's last q
  long vetoed = 0, asked = 0, repelled = 0;
  EXPECT_EQ(allocations_during([&] {
              for (int k = 0; k < 1000; ++k) {
                cycle();
                vetoed += state.holds.vetoed;
                asked += !state.holds.carrier_request.isZero(0);
                repelled += state.clearance.priority > 0;
              }
            }),
            0);
  // Not vacuous: the robot moved; towards the floor the held leg asked its carriers to keep it
  // off its limits, and with its knee locked it vetoed (and with the veto the fallbacks ran).
  EXPECT_GT((state.kinematics.q - q0).lpNorm<Eigen::Infinity>(), 0.05);
  if (c.name == "floor") {
    EXPECT_GT(asked, 100);
  }
  if (c.name == "knee_locked") {
    EXPECT_GT(vetoed, 100) << "vetoed " << vetoed;
  }
  if (c.self_collision || !c.obstacles.empty()) {
    EXPECT_GT(repelled, 10);  // the clearance objective acted, not only measured
  }
}

INSTANTIATE_TEST_SUITE_P(
    Hrp2, CycleAllocations,
    ::testing::Values(Case{"floor", Vec3(0.25, -0.15, 0.05), {}}, Case{"chest", Vec3(0.3, -0.3, 0.8), {}},
                      Case{"speed", Vec3(0.25, -0.15, 0.05), {}, true},
                      Case{"knee_locked", Vec3(0.25, -0.15, 0.05), {"LLEG_JOINT3"}},
                      Case{"hip_carrier_locked", Vec3(0.3, -0.3, 0.8), {"RLEG_JOINT2", "LLEG_JOINT0"}},
                      // The hand across the chest, near the body; and past obstacles of every kind.
                      Case{"self_collision", Vec3(0.13, 0.1, 0.9), {}, false, true},
                      Case{"obstacles", Vec3(0.25, -0.15, 0.05), {}, false, true,
                           {sphere({0.3, -0.2, 0.45}, 0.05), capsule({0.35, -0.5, 0.3}, {0.35, 0.1, 0.3}, 0.02),
                            box({0.3, -0.15, 0.2}, Mat3::Identity(), {0.05, 0.05, 0.02}),
                            half_space({0.5, 0, 0}, {-1, 0, 0})}}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace jointly
