// The allocation counter itself (tests/support/allocation_counter.hpp): each way sdre's code and
// its tests allocate counts once, so that the "allocates nothing" tests can fail.
#include "tests/support/allocation_counter.hpp"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <memory>
#include <string>

namespace {

// Where each allocation escapes to, so that the compiler cannot elide it.
void* volatile g_sink = nullptr;

template <class Allocate>
long count(Allocate allocate) {
  const sdre::test::AllocationCounter counter;
  allocate();
  return counter.count();
}

struct alignas(64) OverAligned {
  double value[8];
};

}  // namespace

TEST_CASE("allocation counter: each kind of allocation counts once", "[allocation-counter]") {
  // NOLINTBEGIN(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
  CHECK(count([] {
          void* p = std::malloc(64);
          g_sink = p;
          std::free(p);
        }) == 1);
  CHECK(count([] {
          void* p = std::calloc(4, 16);
          g_sink = p;
          std::free(p);
        }) == 1);
  void* block = std::malloc(16);
  CHECK(count([&] {
          block = std::realloc(block, 4096);
          g_sink = block;
        }) == 1);
  std::free(block);
  // NOLINTEND(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
  CHECK(count([] {
          auto p = std::make_unique<int>(1);
          g_sink = p.get();
        }) == 1);
  CHECK(count([] {
          auto p = std::make_unique<OverAligned>();
          g_sink = p.get();
        }) == 1);
  CHECK(count([] {
          std::string text(100, 'x');  // beyond the small-string buffer
          g_sink = text.data();
        }) == 1);
  CHECK(count([] {
          Eigen::MatrixXd m = Eigen::MatrixXd::Constant(10, 10, 1.0);  // std::malloc inside Eigen
          g_sink = m.data();
        }) == 1);
  CHECK(count([] {
          Eigen::VectorXd v = Eigen::VectorXd::Zero(10);
          g_sink = v.data();
        }) == 1);
  CHECK(count([] {}) == 0);
}
