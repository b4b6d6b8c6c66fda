// A minimal PNG writer for tests and seed corpora, independent of stb: it
// writes any colour type and bit depth the PNG format has (stb_image_write
// writes only 8-bit grey/RGB/RGBA), so the decoder's conversions can be checked
// against values derived from the PNG specification.
//
// The zlib stream uses stored (uncompressed) deflate blocks, so no compression
// library is needed; CRC-32 and Adler-32 are computed here as the PNG and zlib
// specifications define them. Every scanline uses filter type 0 (None).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace raycaster::testing {

// PNG colour types (PNG specification, IHDR).
enum class PngColor : std::uint8_t { grey = 0, rgb = 2, palette = 3, grey_alpha = 4, rgba = 6 };

inline int png_channels(PngColor type) {
    switch (type) {
        case PngColor::grey: return 1;
        case PngColor::rgb: return 3;
        case PngColor::palette: return 1;
        case PngColor::grey_alpha: return 2;
        case PngColor::rgba: return 4;
    }
    return 0;
}

// CRC-32 as in PNG (ISO 3309, polynomial 0xEDB88320 reflected), bit by bit:
// slow but obviously right, and test images are small.
inline std::uint32_t png_crc32(std::string_view bytes) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (unsigned char b : bytes) {
        crc ^= b;
        for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    return crc ^ 0xFFFFFFFFu;
}

inline void put_be32(std::string& out, std::uint32_t v) {
    out += static_cast<char>(v >> 24);
    out += static_cast<char>(v >> 16);
    out += static_cast<char>(v >> 8);
    out += static_cast<char>(v);
}

// One chunk: length, type, data, CRC over type and data.
inline std::string png_chunk(std::string_view type, std::string_view data) {
    std::string out;
    put_be32(out, static_cast<std::uint32_t>(data.size()));
    std::string body(type);
    body += data;
    out += body;
    put_be32(out, png_crc32(body));
    return out;
}

// A zlib stream (RFC 1950) of stored deflate blocks (RFC 1951, BTYPE 00).
inline std::string zlib_stored(std::string_view data) {
    std::string out = "\x78\x01";  // deflate, 32K window; 0x7801 is a multiple of 31
    std::size_t pos = 0;
    do {
        const std::size_t n = std::min<std::size_t>(65535, data.size() - pos);
        const bool last = pos + n == data.size();
        out += static_cast<char>(last ? 1 : 0);  // BFINAL, BTYPE 00, then byte-aligned
        out += static_cast<char>(n & 0xFF);
        out += static_cast<char>(n >> 8);
        out += static_cast<char>(~n & 0xFF);
        out += static_cast<char>((~n >> 8) & 0xFF);
        out.append(data.substr(pos, n));
        pos += n;
    } while (pos < data.size());
    std::uint32_t a = 1, b = 0;  // Adler-32
    for (unsigned char c : data) {
        a = (a + c) % 65521u;
        b = (b + a) % 65521u;
    }
    put_be32(out, (b << 16) | a);
    return out;
}

inline std::string ihdr_data(std::uint32_t width, std::uint32_t height, int bit_depth, PngColor type,
                             bool interlaced = false) {
    std::string d;
    put_be32(d, width);
    put_be32(d, height);
    d += static_cast<char>(bit_depth);
    d += static_cast<char>(type);
    d += '\0';  // compression: deflate
    d += '\0';  // filter method 0
    d += static_cast<char>(interlaced ? 1 : 0);
    return d;
}

inline const std::string kPngSignature = "\x89PNG\r\n\x1a\n";

// Scanlines for a non-interlaced image: `samples` holds width * height *
// channels values, row-major, each below 2^bit_depth. Samples narrower than a
// byte are packed most significant bit first; 16-bit samples are big-endian.
inline std::string png_scanlines(std::uint32_t width, std::uint32_t height, int bit_depth, PngColor type,
                                 const std::vector<std::uint16_t>& samples) {
    const std::size_t per_row = std::size_t{width} * png_channels(type);
    std::string raw;
    for (std::uint32_t y = 0; y < height; ++y) {
        raw += '\0';  // filter type None
        if (bit_depth == 16) {
            for (std::size_t i = 0; i < per_row; ++i) {
                const std::uint16_t v = samples[y * per_row + i];
                raw += static_cast<char>(v >> 8);
                raw += static_cast<char>(v & 0xFF);
            }
        } else {
            unsigned acc = 0;
            int bits = 0;
            for (std::size_t i = 0; i < per_row; ++i) {
                acc = (acc << bit_depth) | samples[y * per_row + i];
                bits += bit_depth;
                if (bits == 8) {
                    raw += static_cast<char>(acc);
                    acc = 0;
                    bits = 0;
                }
            }
            if (bits > 0) raw += static_cast<char>(acc << (8 - bits));  // pad the row's last byte
        }
    }
    return raw;
}

// A whole PNG file. `palette` (RGB triples) is written as PLTE when not empty.
inline std::string make_png(std::uint32_t width, std::uint32_t height, int bit_depth, PngColor type,
                            const std::vector<std::uint16_t>& samples,
                            const std::vector<std::array<std::uint8_t, 3>>& palette = {}) {
    std::string png = kPngSignature + png_chunk("IHDR", ihdr_data(width, height, bit_depth, type));
    if (!palette.empty()) {
        std::string plte;
        for (const auto& c : palette) plte.append(reinterpret_cast<const char*>(c.data()), 3);
        png += png_chunk("PLTE", plte);
    }
    png += png_chunk("IDAT", zlib_stored(png_scanlines(width, height, bit_depth, type, samples)));
    png += png_chunk("IEND", "");
    return png;
}

}  // namespace raycaster::testing
