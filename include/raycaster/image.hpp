// Image: a value type holding width x height 8-bit RGB pixels, row-major, with
// (0, 0) the top-left pixel. PNG reading and writing live in png.hpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "raycaster/color.hpp"

namespace raycaster {

class Image {
public:
    Image() = default;

    // An image of the given size filled with `fill`. Throws std::invalid_argument
    // when a dimension is negative.
    Image(int width, int height, Color fill = kBlack) : width_(width), height_(height) {
        if (width < 0 || height < 0) {
            throw std::invalid_argument("image size " + std::to_string(width) + "x" +
                                        std::to_string(height) + " is negative");
        }
        // Value-initialised pixels are black, and zeroing them compiles to a memset
        // where a fill with an arbitrary colour is a loop of 3-byte stores.
        pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
        if (fill != kBlack) std::fill(pixels_.begin(), pixels_.end(), fill);
    }

    // Adopts `pixels` (row-major). Throws std::invalid_argument when the pixel
    // count is not width * height.
    Image(int width, int height, std::vector<Color> pixels)
        : width_(width), height_(height), pixels_(std::move(pixels)) {
        if (width < 0 || height < 0 ||
            pixels_.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
            throw std::invalid_argument("image size " + std::to_string(width) + "x" +
                                        std::to_string(height) + " does not match its " +
                                        std::to_string(pixels_.size()) + " pixels");
        }
    }

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return pixels_.empty(); }
    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

    // Unchecked access; (x, y) must satisfy contains(x, y).
    Color at(int x, int y) const { return pixels_[index(x, y)]; }
    Color& at(int x, int y) { return pixels_[index(x, y)]; }

    const std::vector<Color>& pixels() const { return pixels_; }
    std::vector<Color>& pixels() { return pixels_; }

    friend bool operator==(const Image&, const Image&) = default;

private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
    }

    int width_ = 0;
    int height_ = 0;
    std::vector<Color> pixels_;
};

}  // namespace raycaster
