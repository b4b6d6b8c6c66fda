#include "raycaster/png.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <limits>
#include <memory>
#include <new>
#include <span>
#include <stdexcept>
#include <vector>

#include <spng.h>

#include "input_file.hpp"

namespace raycaster {
namespace {

struct SpngFree {
    void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};

// libspng's reason for a failure; running out of memory is not bad input, so it
// becomes bad_alloc.
[[noreturn]] void throw_decoder_error(const std::string& source, const char* doing, int error) {
    if (error == SPNG_EMEM) throw std::bad_alloc();
    throw std::invalid_argument(source + ": " + doing + ": " + spng_strerror(error));
}

std::uint32_t read_be32(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// CRC-32 as PNG defines it (ISO 3309, reflected polynomial 0xEDB88320).
std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return crc;
}

bool is_chunk_type(const std::uint8_t* p) {
    for (int i = 0; i < 4; ++i) {
        const bool letter = (p[i] >= 'A' && p[i] <= 'Z') || (p[i] >= 'a' && p[i] <= 'z');
        if (!letter) return false;
    }
    return true;
}

// The size from the IHDR chunk, which the PNG format requires to come first.
struct PngHeader {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
};

// Checks the file's chunk structure before the decoder sees it: the signature,
// IHDR first, every chunk complete with a matching CRC, up to IEND. The decoder
// reports a cut or damaged file in its own terms; checking here gives each a
// message that says what and where, and the size limit below holds whatever
// limits the decoder has.
// Fuzzing builds skip the CRC comparison (the usual convention), or the
// fuzzer would almost never get past it into the decoder.
PngHeader check_png_structure(std::span<const std::uint8_t> bytes, const std::string& source) {
    if (bytes.size() < sizeof kPngSignature ||
        !std::equal(std::begin(kPngSignature), std::end(kPngSignature), bytes.begin())) {
        throw std::invalid_argument(source + ": not a PNG file (the PNG signature is missing)");
    }
    PngHeader header;
    std::size_t pos = sizeof kPngSignature;
    for (bool first = true;; first = false) {
        const std::size_t left = bytes.size() - pos;
        const std::string at = " at byte " + std::to_string(pos);
        if (left < 8) {
            throw std::invalid_argument(source + ": truncated PNG file (it ends" + at +
                                        (first ? " before the IHDR header)" : " before the IEND chunk)"));
        }
        const std::uint8_t* chunk = bytes.data() + pos;
        const std::uint32_t length = read_be32(chunk);
        if (!is_chunk_type(chunk + 4)) throw std::invalid_argument(source + ": corrupt PNG file (bad chunk type" + at + ")");
        const std::string type(reinterpret_cast<const char*>(chunk + 4), 4);
        if (first && type != "IHDR") {
            throw std::invalid_argument(source + ": corrupt PNG file (the first chunk is " + type + ", not IHDR)");
        }
        if (first && length != 13) {
            throw std::invalid_argument(source + ": corrupt PNG file (IHDR has " + std::to_string(length) +
                                        " bytes, not 13)");
        }
        if (std::uint64_t{length} + 12 > left) {
            throw std::invalid_argument(source + ": truncated PNG file (chunk " + type + at + " needs " +
                                        std::to_string(std::uint64_t{length} + 12) + " bytes, " +
                                        std::to_string(left) + " remain)");
        }
        const std::uint32_t stored_crc = read_be32(chunk + 8 + length);
        const std::uint32_t crc = crc32_update(0xFFFFFFFFu, chunk + 4, std::size_t{length} + 4) ^ 0xFFFFFFFFu;
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
        if (crc != stored_crc) {
            throw std::invalid_argument(source + ": corrupt PNG file (CRC mismatch in chunk " + type + at + ")");
        }
#else
        (void)crc;
        (void)stored_crc;
#endif
        if (first) {
            header.width = read_be32(chunk + 8);
            header.height = read_be32(chunk + 12);
        }
        if (type == "IEND") return header;
        pos += std::size_t{length} + 12;
    }
}

}  // namespace

Image decode_png(std::span<const std::uint8_t> bytes, const std::string& source, std::int64_t max_pixels) {
    if (max_pixels < 1) {
        throw std::invalid_argument(source + ": the pixel limit must be at least 1, got " + std::to_string(max_pixels));
    }
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        throw std::invalid_argument(source + ": file of " + std::to_string(bytes.size()) +
                                    " bytes is too large to decode");
    }
    const PngHeader header = check_png_structure(bytes, source);
    const std::string size_text = std::to_string(header.width) + "x" + std::to_string(header.height);
    if (header.width == 0 || header.height == 0) {
        throw std::invalid_argument(source + ": image is " + size_text + ", it must have at least one pixel");
    }
    // PNG sizes are at most 2^31 - 1 (PNG specification, IHDR), though the field
    // holds 32 bits. Checked before multiplying: two 32-bit sizes overflow a
    // signed 64-bit product (found by fuzz_png; see png_test.cpp).
    constexpr std::uint32_t kPngMaxSize = 0x7FFFFFFFu;
    if (header.width > kPngMaxSize || header.height > kPngMaxSize) {
        throw std::invalid_argument(source + ": corrupt PNG file (image is " + size_text +
                                    ", above the PNG maximum of 2147483647 per side)");
    }
    const std::int64_t pixels = std::int64_t{header.width} * std::int64_t{header.height};
    if (pixels > max_pixels) {
        throw std::invalid_argument(source + ": image is " + size_text + " = " + std::to_string(pixels) +
                                    " pixels, above the limit of " + std::to_string(max_pixels));
    }

    // The chunks are complete and their CRCs were checked above (or are skipped
    // on purpose in fuzzing builds), so libspng need not check them again.
    // libspng decodes straight into the image's own buffer (8-bit RGBA through
    // one row buffer, below): no second copy of the pixels (at 8192 x 8192,
    // 200 MB), and each page faulted in once.
    const std::unique_ptr<spng_ctx, SpngFree> ctx(spng_ctx_new(0));
    if (!ctx) throw std::bad_alloc();
    if (const int e = spng_set_crc_action(ctx.get(), SPNG_CRC_USE, SPNG_CRC_USE)) {
        throw_decoder_error(source, "cannot decode PNG", e);
    }
    if (const int e = spng_set_png_buffer(ctx.get(), bytes.data(), bytes.size())) {
        throw_decoder_error(source, "cannot decode PNG", e);
    }
    std::size_t size = 0;
    if (const int e = spng_decoded_image_size(ctx.get(), SPNG_FMT_RGB8, &size)) {
        throw_decoder_error(source, "not a readable PNG", e);
    }
    if (size != static_cast<std::size_t>(pixels) * sizeof(Color)) {
        // Cannot happen with a conforming decoder; checked because the buffer
        // below is sized from the header.
        throw std::invalid_argument(source + ": decoder reports " + std::to_string(size) + " bytes for a " +
                                    size_text + " header");
    }
    static_assert(sizeof(Color) == 3 && alignof(Color) == 1);
    Image image(static_cast<int>(header.width), static_cast<int>(header.height));
    spng_ihdr ihdr{};
    if (const int e = spng_get_ihdr(ctx.get(), &ihdr)) throw_decoder_error(source, "not a readable PNG", e);
    if (ihdr.color_type == SPNG_COLOR_TYPE_TRUECOLOR_ALPHA && ihdr.bit_depth == 8 && ihdr.interlace_method == 0) {
        // 8-bit RGBA (the course's scenes): libspng's RGBA8 rows are a copy of the
        // file's, its RGB8 rows a slower per-pixel conversion, so rows come as RGBA
        // and drop their alpha here (on large.png 1.50 against 1.75 ms). Interlaced
        // files would hand rows over in pass order: they take the general path.
        if (const int e = spng_decode_image(ctx.get(), nullptr, 0, SPNG_FMT_RGBA8, SPNG_DECODE_PROGRESSIVE)) {
            throw_decoder_error(source, "cannot decode PNG", e);
        }
        std::vector<std::uint8_t> row(std::size_t{header.width} * 4);
        const std::span<Color> dest = image.pixels();
        for (std::size_t y = 0; y < header.height; ++y) {
            const int e = spng_decode_row(ctx.get(), row.data(), row.size());
            if (e != 0 && !(e == SPNG_EOI && y + 1 == header.height)) {
                throw_decoder_error(source, "cannot decode PNG", e);
            }
            Color* out = dest.data() + y * header.width;
            for (std::size_t x = 0; x < header.width; ++x) {
                out[x] = Color{.r = row[4 * x], .g = row[4 * x + 1], .b = row[4 * x + 2]};
            }
        }
        return image;
    }
    if (const int e = spng_decode_image(ctx.get(), image.pixels().data(), size, SPNG_FMT_RGB8, 0)) {
        throw_decoder_error(source, "cannot decode PNG", e);
    }
    return image;
}

Image read_png(const std::string& path, std::int64_t max_pixels) {
    const std::vector<std::uint8_t> bytes =
        detail::read_input_file(path, "PNG file", static_cast<std::uint64_t>(kMaxPngFileBytes));
    return decode_png(bytes, path, max_pixels);
}

}  // namespace raycaster
