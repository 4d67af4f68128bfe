//! Tests that count heap allocations (the cycle and the fuzzy inference allocate nothing once
//! warm) and the footprint tests that check it too: one binary with a counting global
//! allocator, whose counts are per thread, so the tests still run in parallel.

mod counting_alloc;
mod footprint;
mod fuzzy_alloc_free;
mod planner_alloc_free;
