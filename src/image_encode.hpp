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

}  // namespace raycaster::detail
