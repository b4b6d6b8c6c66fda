// Rule 2 for one light without an exp() per pixel.
//
// Each channel of contribution(color, falloff(d2, strength)) is a non-increasing
// function of d^2 taking whole values 0..c: the division -d2 / strength rounds
// monotonically, exp keeps that order whenever consecutive d^2 move its argument
// by more than its sub-ulp error (true for strengths up to 2^40, by a factor of
// thousands), and rounding to float and truncating to 8 bits keep it too. So the
// contribution is constant between the d^2 at which some channel drops a level:
// at most 3 x 255 steps, each found with a handful of exp() calls. A pixel then
// needs only to know which step its d^2 falls in: a table of the step at the
// start of each bucket of d^2 gives it in a look-up, and a step or two more where
// the bucket holds the end of a step.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "raycaster/color.hpp"
#include "raycaster/zeroed_array.hpp"

namespace raycaster::detail {

class FalloffSteps {
public:
    // Beyond this strength the order argument above is not made; use exp().
    static constexpr double kMaxStrength = 1099511627776.0;  // 2^40

    // The steps for d^2 in [0, max_d2]; beyond max_d2 the contribution is taken to
    // be 0, which prepare_light's max_d2 guarantees (a smaller max_d2, the farthest
    // pixel a light reaches, makes steps exact up to there only). Needs 0 < strength <= kMaxStrength
    // and max_d2 < 2^62 (a light's reach within an image; the search adds to it).
    FalloffSteps(Color color, double strength, std::int64_t max_d2);

    // The levels of `color`: the sum of its distinct channel values.
    static std::int64_t levels(Color color);
    // The levels searched for the steps of d^2 in [0, max_d2]: those that some
    // distinct channel drops below by max_d2 (all of them for a reach that ends
    // where the light does; fewer for a bound on what a light reaches).
    static std::int64_t levels(Color color, double strength, std::int64_t max_d2);

    // How many steps there are (the table's size).
    std::size_t size() const { return last_.size(); }

    // contribution(color, falloff(d2, strength)), for 0 <= d2 <= max_d2 (beyond, what
    // the steps end with: black): the step of d2's bucket of d^2, then on up to d2's
    // own (at most one step more per channel).
    Color at(std::int64_t d2) const {
        assert(d2 >= 0);
        std::size_t i = first_[std::min(static_cast<std::size_t>(d2 >> shift_), first_.size() - 1)];
        while (d2 > last_[i]) ++i;
        return color_[i];
    }

private:
    // Step i holds d^2 in (last_[i - 1], last_[i]] (from 0 for i = 0) and gives
    // color_[i]; the final step runs to INT64_MAX and gives black.
    std::vector<std::int64_t> last_;
    std::vector<Color> color_;
    // first_[b]: the step of d^2 = b << shift_, for the buckets of d^2 up to max_d2:
    // a pixel's step is found without a cursor carried from the pixel before (see
    // kernel.cpp, add_runs).
    ZeroedArray<std::uint16_t> first_;  // zeroed_array.hpp: a worker's freed pages are kept for the next render
    int shift_ = 0;
};

}  // namespace raycaster::detail
