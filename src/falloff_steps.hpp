// Rule 2 for one light without an exp() per pixel.
//
// Each channel of contribution(color, falloff(d2, strength)) is a non-increasing
// function of d^2 taking whole values 0..c: the division -d2 / strength rounds
// monotonically, exp keeps that order whenever consecutive d^2 move its argument
// by more than its sub-ulp error (true for strengths up to 2^40, by a factor of
// thousands), and rounding to float and truncating to 8 bits keep it too. So the
// contribution is constant between the d^2 at which some channel drops a level:
// at most 3 x 255 steps, each found with a handful of exp() calls. A pixel then
// needs only to know which step its d^2 falls in, and along a row of pixels
// consecutive d^2 are close, so a cursor finds it in a step or two.
#pragma once

#include <cstdint>
#include <vector>

#include "raycaster/color.hpp"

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

    // Reads the steps at a sequence of d^2: each read costs the number of steps
    // between it and the previous one.
    class Cursor {
    public:
        explicit Cursor(const FalloffSteps& steps) : last_(steps.last_.data()), color_(steps.color_.data()) {}
        // contribution(color, falloff(d2, strength)), for d2 >= 0.
        Color at(std::int64_t d2) {
            while (d2 > last_[i_]) ++i_;
            while (i_ > 0 && d2 <= last_[i_ - 1]) --i_;
            return color_[i_];
        }
        // As at(), for a d2 no smaller than the previous read's.
        Color up(std::int64_t d2) {
            while (d2 > last_[i_]) ++i_;
            return color_[i_];
        }

    private:
        const std::int64_t* last_;
        const Color* color_;
        std::size_t i_ = 0;
    };

private:
    // Step i holds d^2 in (last_[i - 1], last_[i]] (from 0 for i = 0) and gives
    // color_[i]; the final step runs to INT64_MAX and gives black.
    std::vector<std::int64_t> last_;
    std::vector<Color> color_;
};

}  // namespace raycaster::detail
