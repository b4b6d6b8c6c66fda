#include "falloff_steps.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace raycaster::detail {
namespace {

// The largest d2 in [0, max_d2] at which a channel of value c still gives at
// least `level` (1 <= level <= c; at d2 = 0 it gives c). The real solution of
// c * exp(-d2 / strength) = level is a close first guess; from there the search
// gallops to a bracket and bisects it, all with the rule itself.
std::int64_t last_at_level(std::uint8_t c, int level, double strength, std::int64_t max_d2) {
    const auto holds = [&](std::int64_t d2) { return scale_channel(c, falloff(d2, strength)) >= level; };
    const double guess = strength * std::log(static_cast<double>(c) / level);
    std::int64_t lo = 0, hi = max_d2 + 1;  // holds(lo); hi == max_d2 + 1 or !holds(hi)
    const std::int64_t start = std::clamp<std::int64_t>(static_cast<std::int64_t>(guess), 0, max_d2);
    if (holds(start)) {
        lo = start;
        for (std::int64_t step = 1; lo + step <= max_d2; step *= 2) {
            if (!holds(lo + step)) {
                hi = lo + step;
                break;
            }
            lo += step;
        }
    } else {
        hi = start;
        for (std::int64_t step = 1;; step *= 2) {
            if (hi - step <= 0) break;  // lo stays 0, where every level holds
            if (holds(hi - step)) {
                lo = hi - step;
                break;
            }
            hi -= step;
        }
    }
    while (hi - lo > 1) {
        const std::int64_t mid = lo + (hi - lo) / 2;
        (holds(mid) ? lo : hi) = mid;
    }
    return lo;
}

// Equal channels drop at the same d^2: each distinct value is searched once.
struct DistinctChannels {
    explicit DistinctChannels(Color color) : values{color.r, color.g, color.b} {
        std::sort(values, values + 3);
        count = static_cast<int>(std::unique(values, values + 3) - values);
    }
    const std::uint8_t* begin() const { return values; }
    const std::uint8_t* end() const { return values + count; }
    std::uint8_t values[3];
    int count;
};

}  // namespace

std::int64_t FalloffSteps::levels(Color color) {
    std::int64_t n = 0;
    for (const std::uint8_t c : DistinctChannels(color)) n += c;
    return n;
}

std::int64_t FalloffSteps::levels(Color color, double strength, std::int64_t max_d2) {
    if (max_d2 < 0) return 0;
    std::int64_t n = 0;
    for (const std::uint8_t c : DistinctChannels(color)) n += c - scale_channel(c, falloff(max_d2, strength));
    return n;
}

FalloffSteps::FalloffSteps(Color color, double strength, std::int64_t max_d2) {
    assert(strength > 0 && strength <= kMaxStrength);
    assert(max_d2 < (std::int64_t{1} << 62));
    if (max_d2 >= 0) {
        for (const std::uint8_t c : DistinctChannels(color)) {
            // The levels a channel still gives at max_d2 last to max_d2 (the
            // contribution only falls with d^2): only those it drops below are searched.
            const int kept = scale_channel(c, falloff(max_d2, strength));
            if (kept > 0) last_.push_back(max_d2);
            for (int level = kept + 1; level <= c; ++level) {
                last_.push_back(last_at_level(c, level, strength, max_d2));
            }
        }
    }
    std::sort(last_.begin(), last_.end());
    last_.erase(std::unique(last_.begin(), last_.end()), last_.end());
    color_.reserve(last_.size() + 1);
    for (const std::int64_t d2 : last_) color_.push_back(contribution(color, falloff(d2, strength)));
    last_.push_back(std::numeric_limits<std::int64_t>::max());
    color_.push_back(kBlack);
    // Buckets of d^2 a small part of the narrowest steps, those near the light, where
    // the channels together drop a level every strength / levels of d^2, and at most
    // kMostBuckets of them (64 KB; the bound is what decides at 1e5 over a 400 x 400
    // image: buckets 8 wide against steps of about 390 for white). Then few buckets
    // hold the end of a step, and few pixels need the search on from the bucket's
    // step: that search is a branch the CPU mispredicts.
    constexpr std::int64_t kMostBuckets = std::int64_t{1} << 15;
    constexpr double kBucketsPerStep = 64;
    const std::int64_t top = std::max<std::int64_t>(max_d2, 0);
    const double width = strength / (kBucketsPerStep * static_cast<double>(std::max<std::int64_t>(levels(color), 1)));
    while (shift_ < 62 && static_cast<double>(std::int64_t{2} << shift_) <= width) ++shift_;
    while ((top >> shift_) >= kMostBuckets) ++shift_;
    first_ = ZeroedArray<std::uint16_t>(static_cast<std::size_t>(top >> shift_) + 1);
    assert(last_.size() <= 65536);  // 3 x 255 levels and black at most: first_'s indices fit
    // Step i starts bucket b when last_[i - 1] < b << shift_ <= last_[i].
    std::size_t b = 0;
    for (std::size_t i = 0; i < last_.size() && b < first_.size(); ++i) {
        const std::int64_t last = last_[i];
        const std::size_t end = last >= (static_cast<std::int64_t>(first_.size() - 1) << shift_)
                                    ? first_.size()
                                    : static_cast<std::size_t>(last >> shift_) + 1;
        if (end > b) {
            std::fill(first_.data() + b, first_.data() + end, static_cast<std::uint16_t>(i));
            b = end;
        }
    }
}

}  // namespace raycaster::detail
