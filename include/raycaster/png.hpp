// Reading scenes from PNG and writing renders to PNG, BMP, TGA or JPEG.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "raycaster/image.hpp"

namespace raycaster {

// The largest scene read_png accepts unless told otherwise: 64 megapixels
// (8192 x 8192). The CLI rendering a scene that size with 3 lights of 1e4 on the
// sequential engine peaked at 459 MiB resident, about 7.2 bytes per pixel, and
// 16384 x 16384 (--max-pixels 268435456) at 1808 MiB, 7.1 bytes per pixel
// (Release build, tools/io_benchmark, docs/io.md); the CLI's --max-pixels
// raises or lowers the limit.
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

// The output formats, all written by stb_image_write as 8-bit RGB.
enum class ImageFormat {
    png,   // lossless, deflate by libdeflate at kPngLevel
    bmp,   // uncompressed 24-bit BMP
    tga,   // run-length encoded TGA
    jpg,   // baseline JPEG at kJpegQuality: lossy, so not bit-exact
};

// libdeflate's compression level for PNG output (1 fastest .. 12 smallest),
// chosen by tools/io_benchmark: the table is in docs/io.md.
inline constexpr int kPngLevel = 6;

// The PNG row filter stb_image_write applies (-1: it tries all five per row and
// keeps the one with the smallest sum of absolute values; 0-4: none, sub, up,
// average, Paeth for every row), chosen by tools/io_benchmark (docs/io.md): sub
// on every row gave smaller files than stb's per-row choice on the course's
// renders and about the same on an 8192 x 8192 one, where it took about half
// the time of stb's trial of five filters per row.
inline constexpr int kPngFilter = 1;

// JPEG quality for .jpg output (stb_image_write's scale, 1-100).
inline constexpr int kJpegQuality = 90;

// The format named by the extension of `path`, case-insensitively: .png, .bmp,
// .tga, .jpg or .jpeg. Throws std::invalid_argument naming `path` and the
// extension (or its absence) otherwise.
ImageFormat format_for_path(std::string_view path);
std::string_view format_name(ImageFormat format);  // "PNG", "BMP", "TGA", "JPEG"

// Encodes an image in `format`. Throws std::runtime_error for an empty image or
// one too large for the format (PNG: more than about 357 million pixels; TGA and
// JPEG: a side above 65535; BMP: more than 2 GiB of pixels), std::bad_alloc when
// memory runs out.
std::string encode_image(const Image& image, ImageFormat format);
inline std::string encode_png(const Image& image) { return encode_image(image, ImageFormat::png); }

// Writes an image atomically, in the format its extension names
// (format_for_path): into a temporary file beside `path` ("<path>.tmp.XXXXXX",
// same directory so the rename cannot cross file systems), then
// renamed over `path`. So `path` holds either its old content or the whole new
// image, also when the process is killed; only a kill during the write itself
// (after rendering) can leave the temporary file behind. The encoder writes into
// the file as it goes (no copy of the whole file in memory). The new file gets
// mode 0666 minus the umask, like any newly created file.
// Throws std::invalid_argument for an extension that names no format (before
// anything is created); on a failed write the temporary file is removed and
// std::runtime_error names `path` and the system's reason.
void write_image(const std::string& path, const Image& image);
void write_image(const std::string& path, const Image& image, ImageFormat format);

// write_image(path, image, ImageFormat::png), whatever the extension.
inline void write_png(const std::string& path, const Image& image) { write_image(path, image, ImageFormat::png); }

}  // namespace raycaster
