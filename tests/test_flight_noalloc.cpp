// Nothing on the inference path allocates: malloc/calloc/realloc/free are wrapped at link
// time (-Wl,--wrap=...) and operator new/delete replaced; while armed, any call aborts.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>

#include "flight_reference.hpp"
#include "pinpoint/flight/executive.hpp"
#include "generated/random_seed1.hpp"

namespace {
volatile bool g_armed = false;

[[noreturn]] void die(const char* what) {
  std::fputs("test_flight_noalloc: allocation on the inference path: ", stderr);
  std::fputs(what, stderr);
  std::fputs("\n", stderr);
  std::abort();
}
}  // namespace

extern "C" {
void* __real_malloc(std::size_t n);
void* __real_calloc(std::size_t n, std::size_t m);
void* __real_realloc(void* p, std::size_t n);
void __real_free(void* p);
void* __wrap_malloc(std::size_t n) {
  if (g_armed) die("malloc");
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t m) {
  if (g_armed) die("calloc");
  return __real_calloc(n, m);
}
void* __wrap_realloc(void* p, std::size_t n) {
  if (g_armed) die("realloc");
  return __real_realloc(p, n);
}
void __wrap_free(void* p) {
  if (g_armed) die("free");
  __real_free(p);
}
}

void* operator new(std::size_t n) {
  if (g_armed) die("operator new");
  void* p = __real_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) {
  if (g_armed) die("operator new[]");
  void* p = __real_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept {
  if (g_armed) die("operator delete");
  __real_free(p);
}
void operator delete[](void* p) noexcept {
  if (g_armed) die("operator delete[]");
  __real_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  if (g_armed) die("operator delete");
  __real_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  if (g_armed) die("operator delete[]");
  __real_free(p);
}

namespace {

namespace fl = pinpoint::flight;
namespace gen = pinpoint::flight::generated::random_seed1;

template <class A>
void run_armed(const typename A::Blob& w) {
  auto g = std::make_unique<fl::FlightGuidance<A>>();
  auto frame = std::make_unique<fl::FlightCameraFrame>();
  flight_test::Rng rng(1);
  flight_test::random_image(rng, frame->pixels);
  g_armed = true;
  const fl::InitStatus s = fl::init(*g, fl::FlightConfig{}, w);
  fl::reset(*g);
  std::uint32_t inferred = 0;
  for (int k = 0; k < 50; ++k) {
    frame->t_us = k * 200000 - 1000;
    const fl::FlightAltimeterSample alt{2000.0f - k, -20.0f, k != 20};
    const fl::StepOutput o = fl::step(*g, k == 30 ? nullptr : frame.get(), alt, k * 200000);
    inferred += (o.status & fl::kStatusInferred) != 0u ? 1u : 0u;
  }
  g_armed = false;
  EXPECT_EQ(s, fl::InitStatus::kOk);
  EXPECT_EQ(inferred, 48u);
}

TEST(FlightNoAlloc, FloatInitResetStepDoNotAllocate) { run_armed<fl::ArithF32>(gen::kWeightsF32); }
TEST(FlightNoAlloc, FixedInitResetStepDoNotAllocate) { run_armed<fl::ArithQ15>(gen::kWeightsQ15); }

TEST(FlightNoAlloc, TheTrapWorks) {
  EXPECT_DEATH(
      {
        g_armed = true;
        void* volatile p = std::malloc(16);  // volatile: the call cannot be elided
        g_armed = false;
        std::free(p);
      },
      "allocation on the inference path: malloc");
  EXPECT_DEATH(
      {
        g_armed = true;
        int* volatile p = new int(3);
        g_armed = false;
        delete p;
      },
      "operator new");
}

}  // namespace
