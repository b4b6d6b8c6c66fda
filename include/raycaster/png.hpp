// Reading scenes from PNG and writing renders to PNG.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "raycaster/image.hpp"

namespace raycaster {

// The largest scene read_png accepts unless told otherwise: 64 megapixels
// (8192 x 8192). A scene that size, lit by one light on the sequential engine,
// peaked at 660 MB resident (Release build, the CLI: about 10 bytes per pixel);
// the CLI's --max-pixels raises or lowers the limit.
inline constexpr std::int64_t kDefaultMaxPixels = std::int64_t{1} << 26;

// The largest PNG file read_png reads into memory (the decoder takes an int size).
inline constexpr std::int64_t kMaxPngFileBytes = std::int64_t{1} << 30;

// Decodes PNG bytes into an RGB image. Grey, grey+alpha, RGB, RGBA and palette
// images, at any bit depth the PNG format allows (1 to 16), are converted to 8-bit
// RGB: grey g becomes (g, g, g), alpha (and tRNS transparency) is ignored, and a
// 16-bit sample keeps its high byte (v >> 8). Only PNG is accepted (the
// signature is checked), and the header is checked before decoding: a 0x0 image
// or one of more than max_pixels pixels is refused without decoding it.
// Precondition: max_pixels >= 1.
// Throws std::invalid_argument naming `source` and the reason (the decoder's own
// for a corrupt or truncated file); std::bad_alloc when memory runs out.
Image decode_png(std::span<const std::uint8_t> bytes, const std::string& source,
                 std::int64_t max_pixels = kDefaultMaxPixels);

// Reads a PNG file (see decode_png). A missing file, a directory, something that
// is not a regular file (a FIFO, a device) and a file above kMaxPngFileBytes each
// get their own message naming `path`. Throws std::invalid_argument for those and
// for bad content, std::runtime_error when the file exists but cannot be opened or
// read, std::bad_alloc when memory runs out.
Image read_png(const std::string& path, std::int64_t max_pixels = kDefaultMaxPixels);

// Encodes an image as PNG (8-bit RGB). Throws std::runtime_error for an empty
// image or one too large for the encoder (more than about 357 million pixels),
// std::bad_alloc when memory runs out.
std::string encode_png(const Image& image);

// Writes an image as PNG atomically: into a temporary file beside `path`
// ("<path>.tmp.XXXXXX", same directory so the rename cannot cross file systems),
// flushed to disk, then renamed over `path`. So `path` holds either its old
// content or the whole new image, also when the process is killed; only a kill
// during the write itself (after rendering) can leave the temporary file behind.
// The new file gets mode 0666 minus the umask, like any newly created file.
// On failure the temporary file is removed and std::runtime_error names `path`
// and the system's reason.
void write_png(const std::string& path, const Image& image);

}  // namespace raycaster
