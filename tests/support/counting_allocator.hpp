// The counter of the replaced global operator new/delete (counting_allocator.cpp), for the
// no-allocation tests (tests/noalloc/): link counting_allocator.cpp into exactly one program.
// Every form is replaced so that no allocation bypasses the counter and no pointer is freed by a
// deallocator of another family (AddressSanitizer checks that).
#pragma once

#include <atomic>

/// Number of allocations made through the global operator new since start-up.
extern std::atomic<long> g_allocations;
