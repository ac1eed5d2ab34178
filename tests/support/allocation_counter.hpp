#pragma once
// Counts the heap allocations the calling thread makes inside a scope: every operator new (the
// test binary replaces them all, tests/support/allocation_counter.cpp) and every malloc, calloc
// and realloc called from sdre's code or the tests' (the binary is linked with the linker's
// --wrap for those three, tests/CMakeLists.txt). The second part matters: Eigen allocates its
// dynamic matrices with std::malloc, not operator new.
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
