// Reading scenes from PNG and writing renders to PNG.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "raycaster/image.hpp"

namespace raycaster {

// The largest scene read_png accepts unless told otherwise: 64 megapixels
// (an 8192 x 8192 scene needs about 200 MB in memory while it renders).
inline constexpr std::int64_t kDefaultMaxPixels = std::int64_t{1} << 26;

// Decodes PNG bytes into an RGB image. Grey, grey+alpha, RGB and RGBA, at 8 or
// 16 bits, are converted to 8-bit RGB; alpha is ignored. The header is checked
// before decoding: a 0x0 image or one above max_pixels is refused without
// decoding it. Throws std::invalid_argument naming `source` and the reason.
Image decode_png(std::span<const std::uint8_t> bytes, const std::string& source,
                 std::int64_t max_pixels = kDefaultMaxPixels);

// Reads a PNG file (see decode_png). A missing file, a directory or an unreadable
// file get their own message. Throws std::invalid_argument.
Image read_png(const std::string& path, std::int64_t max_pixels = kDefaultMaxPixels);

// Encodes an image as PNG. Throws std::runtime_error when encoding fails.
std::string encode_png(const Image& image);

// Writes an image as PNG atomically: into a temporary file beside `path`, then
// renamed over it, so `path` is either its old content or the whole new image.
// On failure the temporary file is removed and std::runtime_error names the path.
void write_png(const std::string& path, const Image& image);

}  // namespace raycaster
