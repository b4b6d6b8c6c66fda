// The assignment's Task 0 lab: summing a large integer array sequentially and on
// raw pthreads, to see what threads cost and what they buy.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace raycaster::apps {

// The lab's array: element i holds i % 1000, so that the sum has a closed form
// (expected_sum) that checks every result independently of either summation.
std::vector<std::uint32_t> make_sum_array(std::uint64_t elements);

// The sum of make_sum_array(elements), in closed form: q full cycles of
// 0 + 1 + ... + 999 = 499500 plus 0 + ... + (r - 1) for the remainder r.
std::uint64_t expected_sum(std::uint64_t elements);

// A plain loop, no threading code at all.
std::uint64_t sum_sequential(std::span<const std::uint32_t> values);

// `threads` pthreads, each summing a contiguous, balanced chunk (sizes differ
// by at most one; with more threads than elements some chunks are empty) into
// its own slot; the main thread adds the slots after joining every thread.
// Throws std::invalid_argument when threads < 1, std::system_error when a thread
// cannot be started (those already started are joined first).
std::uint64_t sum_parallel(std::span<const std::uint32_t> values, int threads);

}  // namespace raycaster::apps
