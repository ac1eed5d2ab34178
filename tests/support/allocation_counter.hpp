#pragma once
// Counts the heap allocations the calling thread makes inside a scope:
// - every operator new, aligned or not (the test binary replaces them all,
//   tests/support/allocation_counter.cpp);
// - every malloc, calloc and realloc called from the objects linked into the test binary: the
//   tests, sdre's static libraries, and the static archives of its dependencies when
//   SDRE_STATIC_DEPS is on (SUNDIALS, LAPACK, libyaml). The binary is linked with the linker's
//   --wrap for those three (tests/CMakeLists.txt). This part matters: Eigen allocates its
//   dynamic matrices with std::malloc, not operator new.
// Not counted: what shared libraries allocate inside themselves (libstdc++.so's own code, libc,
// the Ipopt and NLopt plugins). tests/support/allocation_counter_test.cpp checks each kind.
namespace sdre::test {

class AllocationCounter {
 public:
  AllocationCounter();  // starts counting on this thread (scopes do not nest)
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const;  // allocations since construction
};

}  // namespace sdre::test
