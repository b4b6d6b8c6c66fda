// Reading scenes and writing renders (png.hpp).
//
// The PNGs read here are written by tests/fuzz/png_bytes.hpp, a writer that
// shares nothing with stb, in every colour type and bit depth the format has.
// The expected pixels follow from the PNG specification and png.hpp's contract:
//   grey g           -> (g, g, g)
//   grey+alpha (g,a) -> (g, g, g)            alpha ignored
//   RGBA             -> RGB                  alpha ignored
//   16-bit sample v  -> v >> 8               the high byte (png.hpp)
//   n-bit grey, n<8  -> v * 255 / (2^n - 1)  PNG spec, "sample depth scaling"
//   palette index i  -> PLTE entry i
// Fixtures are asymmetric (no two pixels alike, red != blue) so that a flip, a
// transpose or a channel swap shows up as a wrong pixel.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz/png_bytes.hpp"
#include "raycaster/png.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

using testing::invalid_argument_message;
using testing::TempDir;
namespace fs = std::filesystem;
using testing::make_png;
using testing::PngColor;

std::span<const std::uint8_t> as_bytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

Image decode(const std::string& png, std::int64_t max_pixels = kDefaultMaxPixels) {
    return decode_png(as_bytes(png), "test.png", max_pixels);
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

void write_file(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ---- Colour types and bit depths -------------------------------------------------

TEST(DecodePng, Grey8BecomesThreeEqualChannels) {
    // 3x2, every pixel distinct: row 0 = 0, 10, 20; row 1 = 200, 254, 255.
    const Image img = decode(make_png(3, 2, 8, PngColor::grey, {0, 10, 20, 200, 254, 255}));
    ASSERT_EQ(img.width(), 3);
    ASSERT_EQ(img.height(), 2);
    EXPECT_EQ(img.at(0, 0), (Color{0, 0, 0}));
    EXPECT_EQ(img.at(1, 0), (Color{10, 10, 10}));
    EXPECT_EQ(img.at(2, 0), (Color{20, 20, 20}));
    EXPECT_EQ(img.at(0, 1), (Color{200, 200, 200}));
    EXPECT_EQ(img.at(1, 1), (Color{254, 254, 254}));
    EXPECT_EQ(img.at(2, 1), (Color{255, 255, 255}));
}

TEST(DecodePng, GreyAlphaIgnoresAlpha) {
    // (grey, alpha) pairs; alpha 0 (fully transparent) must not darken the pixel.
    const Image img = decode(make_png(2, 2, 8, PngColor::grey_alpha, {30, 0, 60, 255, 90, 128, 5, 7}));
    EXPECT_EQ(img.at(0, 0), (Color{30, 30, 30}));
    EXPECT_EQ(img.at(1, 0), (Color{60, 60, 60}));
    EXPECT_EQ(img.at(0, 1), (Color{90, 90, 90}));
    EXPECT_EQ(img.at(1, 1), (Color{5, 5, 5}));
}

TEST(DecodePng, Rgb8KeepsChannelOrderAndLayout) {
    // 2x2: red, blue / green, (1, 2, 3): an R<->B swap or a transpose breaks it.
    const Image img = decode(make_png(2, 2, 8, PngColor::rgb, {255, 0, 0, 0, 0, 255, 0, 255, 0, 1, 2, 3}));
    EXPECT_EQ(img.at(0, 0), (Color{255, 0, 0}));
    EXPECT_EQ(img.at(1, 0), (Color{0, 0, 255}));
    EXPECT_EQ(img.at(0, 1), (Color{0, 255, 0}));
    EXPECT_EQ(img.at(1, 1), (Color{1, 2, 3}));
}

TEST(DecodePng, Rgba8IgnoresAlpha) {
    const Image img = decode(make_png(3, 1, 8, PngColor::rgba, {10, 20, 30, 0, 40, 50, 60, 255, 70, 80, 90, 1}));
    EXPECT_EQ(img.at(0, 0), (Color{10, 20, 30}));
    EXPECT_EQ(img.at(1, 0), (Color{40, 50, 60}));
    EXPECT_EQ(img.at(2, 0), (Color{70, 80, 90}));
}

TEST(DecodePng, Rgba8RowsDecodedOneAtATime) {
    // 8-bit RGBA takes its own path (rows as RGBA, alpha dropped): every pixel of
    // several rows, (x, y) = (x, y, x + 10 y) with alpha 255 - x, lands in place.
    std::vector<std::uint16_t> samples;
    for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < 7; ++x) {
            samples.insert(samples.end(), {static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                           static_cast<std::uint16_t>(x + 10 * y), static_cast<std::uint16_t>(255 - x)});
        }
    }
    const Image img = decode(make_png(7, 5, 8, PngColor::rgba, samples));
    for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < 7; ++x) {
            ASSERT_EQ(img.at(x, y), (Color{static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y),
                                           static_cast<std::uint8_t>(x + 10 * y)}))
                << "(" << x << ", " << y << ")";
        }
    }
}

TEST(DecodePng, Rgb16KeepsTheHighByte) {
    // 0x12AB -> 0x12 = 18, 0xFFFF -> 255, 0x00FF -> 0, 0x8000 -> 128,
    // 0x7FFF -> 127, 0x0100 -> 1.
    const Image img = decode(make_png(2, 1, 16, PngColor::rgb, {0x12AB, 0xFFFF, 0x00FF, 0x8000, 0x7FFF, 0x0100}));
    EXPECT_EQ(img.at(0, 0), (Color{18, 255, 0}));
    EXPECT_EQ(img.at(1, 0), (Color{128, 127, 1}));
}

TEST(DecodePng, Grey16AndGreyAlpha16) {
    // 0xABCD -> 0xAB = 171; 0x0A00 -> 10. Alpha (0x0000, 0xFFFF) ignored.
    const Image grey = decode(make_png(2, 1, 16, PngColor::grey, {0xABCD, 0x0A00}));
    EXPECT_EQ(grey.at(0, 0), (Color{171, 171, 171}));
    EXPECT_EQ(grey.at(1, 0), (Color{10, 10, 10}));
    const Image ga = decode(make_png(2, 1, 16, PngColor::grey_alpha, {0xABCD, 0x0000, 0x0A00, 0xFFFF}));
    EXPECT_EQ(ga.at(0, 0), (Color{171, 171, 171}));
    EXPECT_EQ(ga.at(1, 0), (Color{10, 10, 10}));
}

TEST(DecodePng, Rgba16IgnoresAlpha) {
    // 0x1234 -> 0x12 = 18, 0x5678 -> 0x56 = 86, 0x9ABC -> 0x9A = 154.
    const Image img = decode(make_png(1, 1, 16, PngColor::rgba, {0x1234, 0x5678, 0x9ABC, 0x0000}));
    EXPECT_EQ(img.at(0, 0), (Color{18, 86, 154}));
}

TEST(DecodePng, LowBitDepthGreyIsScaledToFullRange) {
    // 1-bit: 0 -> 0, 1 -> 255. Nine pixels so the row spans two bytes (padding).
    const Image one = decode(make_png(9, 1, 1, PngColor::grey, {1, 0, 1, 1, 0, 0, 0, 1, 1}));
    const std::uint8_t expected_one[9] = {255, 0, 255, 255, 0, 0, 0, 255, 255};
    for (int x = 0; x < 9; ++x) EXPECT_EQ(one.at(x, 0).r, expected_one[x]) << "x = " << x;
    // 2-bit: v * 255 / 3: 0, 85, 170, 255.
    const Image two = decode(make_png(4, 1, 2, PngColor::grey, {3, 2, 1, 0}));
    EXPECT_EQ(two.at(0, 0), (Color{255, 255, 255}));
    EXPECT_EQ(two.at(1, 0), (Color{170, 170, 170}));
    EXPECT_EQ(two.at(2, 0), (Color{85, 85, 85}));
    EXPECT_EQ(two.at(3, 0), (Color{0, 0, 0}));
    // 4-bit: v * 255 / 15 = 17 v: 5 -> 85, 15 -> 255, 1 -> 17.
    const Image four = decode(make_png(3, 1, 4, PngColor::grey, {5, 15, 1}));
    EXPECT_EQ(four.at(0, 0), (Color{85, 85, 85}));
    EXPECT_EQ(four.at(1, 0), (Color{255, 255, 255}));
    EXPECT_EQ(four.at(2, 0), (Color{17, 17, 17}));
}

TEST(DecodePng, PaletteIndicesBecomeTheirColours) {
    const Image img = decode(make_png(3, 1, 8, PngColor::palette, {2, 0, 1}, {{9, 8, 7}, {200, 0, 100}, {1, 2, 250}}));
    EXPECT_EQ(img.at(0, 0), (Color{1, 2, 250}));
    EXPECT_EQ(img.at(1, 0), (Color{9, 8, 7}));
    EXPECT_EQ(img.at(2, 0), (Color{200, 0, 100}));
}

TEST(DecodePng, ManyStoredBlocks) {
    // 200 x 120 RGB = 72 120 bytes of scanlines: two stored deflate blocks.
    // Pixel (x, y) = (x, y, (x + y) % 256).
    std::vector<std::uint16_t> samples;
    for (int y = 0; y < 120; ++y) {
        for (int x = 0; x < 200; ++x) {
            samples.insert(samples.end(), {static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                           static_cast<std::uint16_t>((x + y) % 256)});
        }
    }
    const Image img = decode(make_png(200, 120, 8, PngColor::rgb, samples));
    ASSERT_EQ(img.width(), 200);
    ASSERT_EQ(img.height(), 120);
    for (int y = 0; y < 120; y += 7) {
        for (int x = 0; x < 200; x += 13) {
            ASSERT_EQ(img.at(x, y), (Color{static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y),
                                           static_cast<std::uint8_t>((x + y) % 256)}))
                << "(" << x << ", " << y << ")";
        }
    }
}

// ---- Limits, checked from the header before decoding ---------------------------------

// A PNG with only a header (no image data): decoding it would fail, so a refusal
// that names the size and the limit shows the check came first.
std::string header_only_png(std::uint32_t w, std::uint32_t h) {
    return testing::kPngSignature + testing::png_chunk("IHDR", testing::ihdr_data(w, h, 8, PngColor::rgb)) +
           testing::png_chunk("IEND", "");
}

TEST(DecodePngLimits, ZeroSizeIsRefused) {
    for (auto [w, h] : {std::pair{0u, 5u}, std::pair{5u, 0u}, std::pair{0u, 0u}}) {
        const std::string msg = invalid_argument_message([&] { decode(header_only_png(w, h)); });
        const std::string size = std::to_string(w) + "x" + std::to_string(h);
        EXPECT_TRUE(starts_with(msg, "test.png: ")) << msg;
        EXPECT_NE(msg.find("image is " + size + ", it must have at least one pixel"), std::string::npos) << msg;
    }
}

TEST(DecodePngLimits, PixelLimitIsInclusive) {
    // 5 x 4 = 20 pixels: allowed with a limit of 20, refused with 19.
    const std::string png = make_png(5, 4, 8, PngColor::grey, std::vector<std::uint16_t>(20, 100));
    EXPECT_EQ(decode(png, 20).width(), 5);
    const std::string msg = invalid_argument_message([&] { decode(png, 19); });
    EXPECT_EQ(msg, "test.png: image is 5x4 = 20 pixels, above the limit of 19");
}

TEST(DecodePngLimits, HugeHeaderIsRefusedWithoutDecoding) {
    // 100000 x 100000 = 10^10 pixels, far above 2^26; the file has no pixel data.
    const std::string msg = invalid_argument_message([&] { decode(header_only_png(100000, 100000)); });
    EXPECT_EQ(msg, "test.png: image is 100000x100000 = 10000000000 pixels, above the limit of 67108864");
    // The largest values a PNG header can hold (2^31 - 1 each) do not overflow the product.
    const std::string big = invalid_argument_message([&] { decode(header_only_png(2147483647u, 2147483647u)); });
    EXPECT_NE(big.find("= 4611686014132420609 pixels, above the limit"), std::string::npos) << big;
}

// Regression (found by fuzz_png, tests/fuzz/corpus_png/crash_pixel_count_overflow.png):
// a header of 4026531840 x 4294967293 made decode_png compute the pixel count as
// a signed 64-bit product of two 32-bit sizes, which overflows (UBSan: "signed
// integer overflow"); the limit check then compared garbage. The PNG format caps
// each side at 2^31 - 1, so larger sizes are now refused before multiplying.
TEST(DecodePngLimits, SidesAbove2To31AreCorruptNotOverflowed) {
    EXPECT_EQ(invalid_argument_message([&] { decode(header_only_png(4026531840u, 4294967293u)); }),
              "test.png: corrupt PNG file (image is 4026531840x4294967293, above the PNG maximum of 2147483647 "
              "per side)");
    EXPECT_EQ(invalid_argument_message([&] { decode(header_only_png(1, 2147483648u)); }),
              "test.png: corrupt PNG file (image is 1x2147483648, above the PNG maximum of 2147483647 per side)");
    // 2^31 - 1 itself is a legal side: refused by the pixel limit instead.
    EXPECT_EQ(invalid_argument_message([&] { decode(header_only_png(2147483647u, 1)); }),
              "test.png: image is 2147483647x1 = 2147483647 pixels, above the limit of 67108864");
}

TEST(DecodePngLimits, DefaultLimitIs8192Squared) {
    // 8192 x 8192 = 2^26 passes the size check and then fails to decode (no data);
    // 8193 x 8192 is refused by the size check.
    EXPECT_EQ(kDefaultMaxPixels, 8192 * 8192);
    const std::string at_limit = invalid_argument_message([&] { decode(header_only_png(8192, 8192)); });
    EXPECT_EQ(at_limit.find("above the limit"), std::string::npos) << at_limit;
    EXPECT_TRUE(starts_with(at_limit, "test.png: ")) << at_limit;
    const std::string above = invalid_argument_message([&] { decode(header_only_png(8193, 8192)); });
    EXPECT_NE(above.find("above the limit of 67108864"), std::string::npos) << above;
}

TEST(DecodePngLimits, LimitMustBePositive) {
    const std::string png = make_png(1, 1, 8, PngColor::grey, {1});
    EXPECT_THROW(decode(png, 0), std::invalid_argument);
    EXPECT_THROW(decode(png, -5), std::invalid_argument);
}

// ---- Corrupt and truncated files ----------------------------------------------------

TEST(DecodePngCorrupt, NotAPng) {
    for (const std::string& bytes : {std::string(""), std::string("hello"), std::string("\xff\xd8\xff\xe0 JFIF..."),
                                     std::string("BM\x36\0\0\0\0\0\0\0\x36\0\0\0", 14),
                                     std::string("\x89PNG\r\n\x1a", 7)}) {
        const std::string msg = invalid_argument_message([&] { decode(bytes); });
        EXPECT_EQ(msg, "test.png: not a PNG file (the PNG signature is missing)") << "input size " << bytes.size();
    }
}

TEST(DecodePngCorrupt, SignatureOnlyOrNoIhdr) {
    EXPECT_EQ(invalid_argument_message([&] { decode(testing::kPngSignature); }),
              "test.png: truncated PNG file (it ends at byte 8 before the IHDR header)");
    EXPECT_EQ(invalid_argument_message([&] {
                  decode(testing::kPngSignature + testing::png_chunk("IDAT", "0123456789abcdef"));
              }),
              "test.png: corrupt PNG file (the first chunk is IDAT, not IHDR)");
    EXPECT_EQ(invalid_argument_message([&] { decode(testing::kPngSignature + testing::png_chunk("IHDR", "short")); }),
              "test.png: corrupt PNG file (IHDR has 5 bytes, not 13)");
}

TEST(DecodePngCorrupt, EveryTruncationIsReportedAsSuch) {
    // 4x3 RGB: signature (8) + IHDR chunk (12 + 13) + IDAT chunk (12 + 50) + IEND (12)
    // = 107 bytes. Every proper prefix is refused, naming the file and the cut.
    const std::string png = make_png(4, 3, 8, PngColor::rgb, std::vector<std::uint16_t>(36, 77));
    ASSERT_EQ(png.size(), 107u);
    EXPECT_EQ(decode(png).at(3, 2), (Color{77, 77, 77}));
    for (std::size_t n = 8; n < png.size(); ++n) {
        SCOPED_TRACE("first " + std::to_string(n) + " of " + std::to_string(png.size()) + " bytes");
        const std::string msg = invalid_argument_message([&] { decode(png.substr(0, n)); });
        EXPECT_TRUE(starts_with(msg, "test.png: truncated PNG file (")) << msg;
    }
    // Three examples in full: the cut inside IHDR, inside IDAT, and IEND missing.
    EXPECT_EQ(invalid_argument_message([&] { decode(png.substr(0, 20)); }),
              "test.png: truncated PNG file (chunk IHDR at byte 8 needs 25 bytes, 12 remain)");
    EXPECT_EQ(invalid_argument_message([&] { decode(png.substr(0, 50)); }),
              "test.png: truncated PNG file (chunk IDAT at byte 33 needs 62 bytes, 17 remain)");
    EXPECT_EQ(invalid_argument_message([&] { decode(png.substr(0, 95)); }),
              "test.png: truncated PNG file (it ends at byte 95 before the IEND chunk)");
}

TEST(DecodePngCorrupt, DamagedBytesFailTheCrc) {
    std::string png = make_png(4, 3, 8, PngColor::rgb, std::vector<std::uint16_t>(36, 77));
    png[33 + 8 + 20] ^= 0x01;  // one bit of IDAT's data
    EXPECT_EQ(invalid_argument_message([&] { decode(png); }),
              "test.png: corrupt PNG file (CRC mismatch in chunk IDAT at byte 33)");
    std::string bad_type = make_png(1, 1, 8, PngColor::grey, {1});
    bad_type[33 + 4] = '\x01';  // IDAT's type is no longer letters
    EXPECT_EQ(invalid_argument_message([&] { decode(bad_type); }),
              "test.png: corrupt PNG file (bad chunk type at byte 33)");
}

// A decoder failure names the file and gives libspng's reason (spng_strerror)
// after "not a readable PNG: " (its header read) or "cannot decode PNG: " (the
// decode). The reasons below are libspng's for each case.
std::string decoder_message(const std::string& step, const std::string& reason) {
    return "test.png: " + step + ": " + reason;
}

TEST(DecodePngCorrupt, BadZlibDataAndBadHeaderFields) {
    const std::string ihdr = testing::png_chunk("IHDR", testing::ihdr_data(2, 2, 8, PngColor::rgb));
    // Not a zlib stream at all: the header bytes 'g' 'a' give 103 * 256 + 97 = 26465,
    // and 26465 % 31 = 22, not 0.
    EXPECT_EQ(invalid_argument_message([&] {
        decode(testing::kPngSignature + ihdr + testing::png_chunk("IDAT", "garbage, not zlib") +
               testing::png_chunk("IEND", ""));
    }),
              decoder_message("cannot decode PNG", "IDAT stream error"));
    // A zlib stream holding 4 bytes, where 2 rows of 2 RGB pixels need 2 * (1 + 6) = 14.
    EXPECT_EQ(invalid_argument_message([&] {
        decode(testing::kPngSignature + ihdr + testing::png_chunk("IDAT", testing::zlib_stored("\0abc")) +
               testing::png_chunk("IEND", ""));
    }),
              decoder_message("cannot decode PNG", "IDAT stream too short"));
    // The same on the 8-bit RGBA path: 2 rows of 2 RGBA pixels need 2 * (1 + 8) = 18.
    const std::string rgba = testing::png_chunk("IHDR", testing::ihdr_data(2, 2, 8, PngColor::rgba));
    EXPECT_EQ(invalid_argument_message([&] {
        decode(testing::kPngSignature + rgba + testing::png_chunk("IDAT", testing::zlib_stored("\0abc")) +
               testing::png_chunk("IEND", ""));
    }),
              decoder_message("cannot decode PNG", "IDAT stream too short"));
    // Bit depth 7 does not exist; nor does colour type 5 (odd, and not 3): both
    // refused by the header read.
    EXPECT_EQ(invalid_argument_message([&] {
        decode(testing::kPngSignature + testing::png_chunk("IHDR", testing::ihdr_data(2, 2, 7, PngColor::grey)) +
               testing::png_chunk("IEND", ""));
    }),
              decoder_message("not a readable PNG", "invalid bit depth"));
    EXPECT_EQ(invalid_argument_message([&] {
        decode(testing::kPngSignature +
               testing::png_chunk("IHDR", testing::ihdr_data(2, 2, 8, static_cast<PngColor>(5))) +
               testing::png_chunk("IEND", ""));
    }),
              decoder_message("not a readable PNG", "invalid color type"));
    // A palette image without its palette: refused when its data is decoded.
    EXPECT_EQ(invalid_argument_message([&] {
        decode(testing::kPngSignature + testing::png_chunk("IHDR", testing::ihdr_data(1, 1, 8, PngColor::palette)) +
               testing::png_chunk("IDAT", testing::zlib_stored(std::string("\0\0", 2))) +
               testing::png_chunk("IEND", ""));
    }),
              decoder_message("cannot decode PNG", "missing PLTE for indexed image"));
}

// Regression (found by fuzz_png, tests/fuzz/corpus_png/crash_empty_idat_null_memcpy.png):
// an IDAT chunk of length 0 before any image data made stb_image (the decoder
// then) call memcpy with a null destination (its data buffer is allocated only
// for a non-empty chunk): undefined behaviour, reported by UBSan. The PNG format
// allows empty IDAT chunks; the image must come out exactly as without them,
// whichever decoder reads it (libspng now takes them as they are).
TEST(DecodePngCorrupt, EmptyIdatChunksAreHarmless) {
    const std::string ihdr = testing::png_chunk("IHDR", testing::ihdr_data(2, 1, 8, PngColor::rgb));
    const std::string data = testing::png_chunk("IDAT", testing::zlib_stored(std::string("\0\x01\x02\x03\x04\x05\x06", 7)));
    const std::string empty = testing::png_chunk("IDAT", "");
    const std::string iend = testing::png_chunk("IEND", "");
    for (const std::string& png : {testing::kPngSignature + ihdr + empty + data + iend,
                                   testing::kPngSignature + ihdr + empty + empty + data + empty + iend}) {
        const Image img = decode(png);
        EXPECT_EQ(img.at(0, 0), (Color{1, 2, 3}));
        EXPECT_EQ(img.at(1, 0), (Color{4, 5, 6}));
    }
    // Only empty IDAT chunks: no image data at all, refused with the decoder's reason
    // (libspng finds the zlib stream empty).
    EXPECT_EQ(invalid_argument_message([&] { decode(testing::kPngSignature + ihdr + empty + iend); }),
              decoder_message("cannot decode PNG", "IDAT stream too short"));
}

// Every file of the fuzzers' seed corpus either decodes or is refused with
// std::invalid_argument; the fuzzers' crash reproducers, if any were kept, are
// there too (tests/fuzz/corpus_png/).
TEST(DecodePngCorpus, SeedsDecodeOrAreRefusedCleanly) {
    const fs::path dir = fs::path(RAYCASTER_SOURCE_DIR) / "tests" / "fuzz" / "corpus_png";
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        ++files;
        const std::string bytes = read_file(entry.path());
        try {
            const Image img = decode_png(as_bytes(bytes), entry.path().filename().string(), 1 << 20);
            EXPECT_FALSE(img.empty()) << entry.path();
        } catch (const std::invalid_argument&) {
        }
    }
    EXPECT_GE(files, 5);
}

// ---- Files ------------------------------------------------------------------------

TEST(ReadPng, MissingFileDirectoryFifoAndEmptyFileEachHaveTheirMessage) {
    TempDir dir;
    const std::string missing = (dir.path() / "missing.png").string();
    EXPECT_EQ(invalid_argument_message([&] { read_png(missing); }), missing + ": no such file");

    const std::string in_missing_dir = (dir.path() / "nodir" / "x.png").string();
    EXPECT_EQ(invalid_argument_message([&] { read_png(in_missing_dir); }), in_missing_dir + ": no such file");

    EXPECT_EQ(invalid_argument_message([&] { read_png(dir.path().string()); }),
              dir.path().string() + ": is a directory, not a PNG file");

    const std::string fifo = (dir.path() / "fifo.png").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(invalid_argument_message([&] { read_png(fifo); }),
              fifo + ": is not a regular file (a PNG file was expected)");

    const std::string empty = (dir.path() / "empty.png").string();
    write_file(empty, "");
    EXPECT_EQ(invalid_argument_message([&] { read_png(empty); }),
              empty + ": not a PNG file (the PNG signature is missing)");

    const std::string file_as_dir = (dir.path() / "empty.png" / "x.png").string();
    EXPECT_NE(invalid_argument_message([&] { read_png(file_as_dir); }).find(file_as_dir + ": no such file"),
              std::string::npos);
}

TEST(ReadPng, UnreadableFileIsARuntimeError) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: file permissions do not stop reads";
    TempDir dir;
    const fs::path path = dir.path() / "locked.png";
    write_file(path, make_png(1, 1, 8, PngColor::grey, {1}));
    fs::permissions(path, fs::perms::none);
    try {
        read_png(path.string());
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open PNG file: Permission denied");
    }
}

TEST(ReadPng, ReadsAFileAndAppliesTheLimit) {
    TempDir dir;
    const fs::path path = dir.path() / "scene.png";
    write_file(path, make_png(2, 1, 8, PngColor::rgb, {1, 2, 3, 4, 5, 6}));
    const Image img = read_png(path.string());
    EXPECT_EQ(img.at(0, 0), (Color{1, 2, 3}));
    EXPECT_EQ(img.at(1, 0), (Color{4, 5, 6}));
    EXPECT_EQ(invalid_argument_message([&] { read_png(path.string(), 1); }),
              path.string() + ": image is 2x1 = 2 pixels, above the limit of 1");
}

// ---- Writing ----------------------------------------------------------------------

Image asymmetric_image() {
    // An 'L' of red on blue, 3x4: no symmetry maps it onto itself.
    Image img(3, 4, Color{0, 0, 255});
    for (int y = 0; y < 4; ++y) img.at(0, y) = {255, 0, 0};
    img.at(1, 3) = img.at(2, 3) = {255, 0, 0};
    return img;
}

TEST(WritePng, RoundTripsAndLeavesNoTemporaryFile) {
    TempDir dir;
    const fs::path out = dir.path() / "out.png";
    write_png(out.string(), asymmetric_image());
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.png"});
    EXPECT_TRUE(testing::same_image(asymmetric_image(), read_png(out.string())));
}

TEST(WritePng, ReplacesAnExistingFileWhole) {
    TempDir dir;
    const fs::path out = dir.path() / "out.png";
    write_file(out, std::string(100000, 'x'));  // longer than the new PNG: no old tail may remain
    write_png(out.string(), asymmetric_image());
    EXPECT_EQ(read_file(out), encode_png(asymmetric_image()));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.png"});
}

TEST(WritePng, NewFileGetsTheUmaskMode) {
    TempDir dir;
    const fs::path out = dir.path() / "out.png";
    const mode_t old = ::umask(022);
    write_png(out.string(), asymmetric_image());
    ::umask(old);
    struct stat info {};
    ASSERT_EQ(::stat(out.c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 0777, 0644u);  // 0666 & ~022, not mkstemp's 0600
}

TEST(WritePng, FailuresLeaveNothingBehind) {
    TempDir dir;
    // Into a directory that does not exist: the temporary file cannot be created.
    const std::string missing = (dir.path() / "nodir" / "out.png").string();
    try {
        write_png(missing, asymmetric_image());
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()),
                  missing + ": cannot create a temporary file beside it: No such file or directory");
    }
    // Onto an existing directory: the rename fails; the directory and its
    // content stay, and the temporary file is removed.
    const fs::path target = dir.path() / "target";
    fs::create_directories(target / "inside");
    try {
        write_png(target.string(), asymmetric_image());
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(starts_with(e.what(), target.string() + ": cannot rename into place: ")) << e.what();
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"target"});
    EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST(WritePng, UnwritableDirectory) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: directory permissions do not stop writes";
    TempDir dir;
    const fs::path locked = dir.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(write_png((locked / "out.png").string(), asymmetric_image()), std::runtime_error);
    fs::permissions(locked, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(locked));
}

TEST(EncodePng, EmptyImageIsRefused) {
    EXPECT_THROW(encode_png(Image()), std::runtime_error);
    EXPECT_THROW(encode_png(Image(0, 7)), std::runtime_error);
}

}  // namespace
}  // namespace raycaster
