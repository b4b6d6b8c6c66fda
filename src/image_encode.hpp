// The encoders behind encode_image and write_image (png.hpp): stb_image_write,
// compiled in src/image_encode.cpp with libdeflate as its PNG deflate.
#pragma once

#include <cstddef>
#include <string>

#include "raycaster/png.hpp"

namespace raycaster::detail {

// Receives the encoded bytes in pieces, in order. Returns false to report a
// failed write (the encoder then stops as soon as it can).
struct ByteSink {
    virtual bool put(const void* data, std::size_t size) = 0;

protected:
    ~ByteSink() = default;
};

// Encodes `image` in `format` into `sink`; PNG at libdeflate's `png_level`
// (0 = stored, 1 fastest .. 12 smallest). Throws std::runtime_error for an empty
// image or one the format cannot hold (naming the size and the format),
// std::bad_alloc when memory runs out. Returns false when the sink failed.
bool encode_to(const Image& image, ImageFormat format, ByteSink& sink, int png_level = kPngLevel);

// The PNG row filter: -1 lets stb_image_write try all five on every row and keep
// the one with the smallest sum of absolute values; 0-4 forces none, sub, up,
// average or Paeth. For tools/io_bench only: it sets a global of stb's, so it
// must not run while another thread encodes. The library's is kPngFilter.
void set_png_filter_for_measurement(int filter);

}  // namespace raycaster::detail
