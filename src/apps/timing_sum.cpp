#include "apps/timing_sum.hpp"

#include <pthread.h>

#include <stdexcept>
#include <string>
#include <system_error>

#include "engines/split.hpp"

namespace raycaster::apps {

std::vector<std::uint32_t> make_sum_array(std::uint64_t elements) {
    std::vector<std::uint32_t> values(elements);
    for (std::uint64_t i = 0; i < elements; ++i) values[i] = static_cast<std::uint32_t>(i % 1000);
    return values;
}

std::uint64_t expected_sum(std::uint64_t elements) {
    const std::uint64_t q = elements / 1000;
    const std::uint64_t r = elements % 1000;
    return q * 499500 + (r == 0 ? 0 : r * (r - 1) / 2);
}

std::uint64_t sum_sequential(std::span<const std::uint32_t> values) {
    std::uint64_t sum = 0;
    for (const std::uint32_t v : values) sum += v;
    return sum;
}

namespace {

// One thread's chunk and result. Padded to its own cache line so that the
// threads' writes do not share one (false sharing would be measured otherwise).
struct alignas(64) Chunk {
    const std::uint32_t* begin = nullptr;
    const std::uint32_t* end = nullptr;
    std::uint64_t sum = 0;
};

void* sum_chunk(void* arg) {
    auto* chunk = static_cast<Chunk*>(arg);
    std::uint64_t sum = 0;
    for (const std::uint32_t* p = chunk->begin; p != chunk->end; ++p) sum += *p;
    chunk->sum = sum;
    return nullptr;
}

}  // namespace

std::uint64_t sum_parallel(std::span<const std::uint32_t> values, int threads) {
    if (threads < 1) throw std::invalid_argument("sum_parallel: threads must be >= 1, got " + std::to_string(threads));
    const auto n = static_cast<std::size_t>(threads);
    std::vector<Chunk> chunks(n);
    std::vector<pthread_t> ids(n);
    for (std::size_t t = 0; t < n; ++t) {
        const detail::Range range = detail::split(values.size(), n, t);
        chunks[t].begin = values.data() + range.begin;
        chunks[t].end = values.data() + range.end;
        if (const int err = pthread_create(&ids[t], nullptr, sum_chunk, &chunks[t]); err != 0) {
            for (std::size_t k = 0; k < t; ++k) pthread_join(ids[k], nullptr);
            throw std::system_error(err, std::generic_category(),
                                    "sum_parallel: starting thread " + std::to_string(t) + " of " +
                                        std::to_string(threads));
        }
    }
    std::uint64_t sum = 0;
    for (std::size_t t = 0; t < n; ++t) {
        pthread_join(ids[t], nullptr);
        sum += chunks[t].sum;
    }
    return sum;
}

}  // namespace raycaster::apps
