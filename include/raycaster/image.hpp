// Image: a value type holding width x height 8-bit RGB pixels, row-major, with
// (0, 0) the top-left pixel. PNG reading and writing live in png.hpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "raycaster/color.hpp"
#include "raycaster/zeroed_array.hpp"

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
        // The storage starts black (zero bytes) without a pass over it: a large
        // image's fresh pages cost nothing until written (a reused block is
        // cleared with a memset; zeroed_array.hpp).
        pixels_ = detail::ZeroedArray<Color>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
        if (fill != kBlack) std::fill_n(pixels_.data(), pixels_.size(), fill);
    }

    // An image of the given size holding `pixels` (row-major). Throws
    // std::invalid_argument when the pixel count is not width * height.
    Image(int width, int height, const std::vector<Color>& pixels) : width_(width), height_(height) {
        if (width < 0 || height < 0 ||
            pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
            throw std::invalid_argument("image size " + std::to_string(width) + "x" +
                                        std::to_string(height) + " does not match its " +
                                        std::to_string(pixels.size()) + " pixels");
        }
        pixels_ = detail::ZeroedArray<Color>(pixels.size());
        std::copy(pixels.begin(), pixels.end(), pixels_.data());
    }

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return pixels_.empty(); }
    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

    // Unchecked access; (x, y) must satisfy contains(x, y).
    Color at(int x, int y) const { return pixels_[index(x, y)]; }
    Color& at(int x, int y) { return pixels_[index(x, y)]; }

    // Every pixel, row-major: pixel (x, y) is pixels()[y * width() + x].
    std::span<const Color> pixels() const { return pixels_.span(); }
    std::span<Color> pixels() { return pixels_.span(); }

    // A moved-from image is empty (0 x 0).
    Image(const Image&) = default;
    Image& operator=(const Image&) = default;
    Image(Image&& other) noexcept
        : width_(std::exchange(other.width_, 0)), height_(std::exchange(other.height_, 0)),
          pixels_(std::move(other.pixels_)) {}
    Image& operator=(Image&& other) noexcept {
        width_ = std::exchange(other.width_, 0);
        height_ = std::exchange(other.height_, 0);
        pixels_ = std::move(other.pixels_);
        return *this;
    }

    friend bool operator==(const Image& a, const Image& b) {
        static_assert(sizeof(Color) == 3);  // no padding: equal pixels are equal bytes
        return a.width_ == b.width_ && a.height_ == b.height_ && a.pixels_.size() == b.pixels_.size() &&
               (a.pixels_.empty() || std::memcmp(a.pixels_.data(), b.pixels_.data(), a.pixels_.size() * 3) == 0);
    }

private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
    }

    int width_ = 0;
    int height_ = 0;
    detail::ZeroedArray<Color> pixels_;
};

}  // namespace raycaster
