#pragma once
// Counts the C++ heap allocations of this program (the global operator new
// is replaced in allocation_counter.cc), so that the binary can report, and
// the tests check, that its control loop allocates nothing.

#include <cstdint>

namespace hoptune::app {

/// Number of calls of any global operator new so far.
std::uint64_t allocationCount();

}  // namespace hoptune::app
