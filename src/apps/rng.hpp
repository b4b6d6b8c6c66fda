// The one random source of the generated scenes (timing's, the accuracy study's,
// the hard-case tests'): std::mt19937_64, whose output sequence the C++ standard
// fixes, mapped to ranges by plain modulo rather than by the standard library's
// distributions, whose algorithms differ between libraries, so that the same seed
// gives the same scene with any compiler. The modulo bias is below 2^-40 for the
// small ranges used.
#pragma once

#include <cstdint>
#include <random>

namespace raycaster::apps {

class Rng {
public:
    explicit Rng(std::uint64_t seed) : engine_(seed) {}

    // A uniform integer in [lo, hi]; lo <= hi.
    int between(int lo, int hi) {
        const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
        return lo + static_cast<int>(engine_() % span);
    }

    // True with the given percent chance (0-100).
    bool chance(int percent) { return between(0, 99) < percent; }

private:
    std::mt19937_64 engine_;
};

}  // namespace raycaster::apps
