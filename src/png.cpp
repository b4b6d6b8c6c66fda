#include "raycaster/png.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include <stb_image.h>
#include <stb_image_write.h>

#include "input_file.hpp"

namespace raycaster {
namespace {

struct StbFree {
    void operator()(unsigned char* p) const { stbi_image_free(p); }
};

std::string reason() {
    const char* r = stbi_failure_reason();
    return r ? r : "unknown decoder error";
}

// stb_image reports a failed allocation as a reason string like any corrupt
// file; an out-of-memory condition is not bad input, so it becomes bad_alloc.
[[noreturn]] void throw_decoder_error(const std::string& source, const char* doing) {
    const std::string why = reason();
    if (why == "outofmem") throw std::bad_alloc();
    throw std::invalid_argument(source + ": " + doing + ": " + why);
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
    std::vector<std::size_t> empty_idat;  // byte offsets of IDAT chunks with no data
};

// Checks the file's chunk structure before the decoder sees it: the signature,
// IHDR first, every chunk complete with a matching CRC, up to IEND. stb_image
// does not check CRCs and, given a truncated file, reports the missing bytes
// as an unknown chunk whose name is made of zero bytes (an empty reason);
// checking here gives a cut or damaged file a message that says so, and the
// size limit below holds whatever limits the decoder has.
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
        if (type == "IDAT" && length == 0) header.empty_idat.push_back(pos);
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

    // An IDAT chunk may be empty (it adds nothing to the compressed stream), but
    // stb_image, given one before any data, copies 0 bytes to a null pointer,
    // which is undefined behaviour (found by fuzz_png; see png_test.cpp). Such
    // chunks are dropped from a copy of the file, which then means the same.
    std::vector<std::uint8_t> without_empty_idat;
    if (!header.empty_idat.empty()) {
        without_empty_idat.reserve(bytes.size());
        std::size_t from = 0;
        for (const std::size_t at : header.empty_idat) {
            without_empty_idat.insert(without_empty_idat.end(), bytes.begin() + static_cast<std::ptrdiff_t>(from),
                                      bytes.begin() + static_cast<std::ptrdiff_t>(at));
            from = at + 12;  // length, type and CRC: 12 bytes, no data
        }
        without_empty_idat.insert(without_empty_idat.end(), bytes.begin() + static_cast<std::ptrdiff_t>(from),
                                  bytes.end());
        bytes = without_empty_idat;
    }

    const int length = static_cast<int>(bytes.size());
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes.data(), length, &w, &h, &channels)) {
        throw_decoder_error(source, "not a readable PNG");
    }
    std::unique_ptr<unsigned char, StbFree> data(stbi_load_from_memory(bytes.data(), length, &w, &h, &channels, 3));
    if (!data) throw_decoder_error(source, "cannot decode PNG");
    if (std::int64_t{w} != header.width || std::int64_t{h} != header.height) {
        // Cannot happen with a conforming decoder; checked because the pixel
        // count below is derived from the header.
        throw std::invalid_argument(source + ": decoder reports " + std::to_string(w) + "x" + std::to_string(h) +
                                    " for a " + size_text + " header");
    }
    std::vector<Color> px(static_cast<std::size_t>(pixels));
    const unsigned char* rgb = data.get();
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
    return Image(w, h, std::move(px));
}

Image read_png(const std::string& path, std::int64_t max_pixels) {
    const std::vector<std::uint8_t> bytes =
        detail::read_input_file(path, "PNG file", static_cast<std::uint64_t>(kMaxPngFileBytes));
    return decode_png(bytes, path, max_pixels);
}

namespace {

// The process's umask, without changing it (022 where /proc does not say).
mode_t current_umask() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
    }
    return 022;
}

}  // namespace

std::string encode_png(const Image& image) {
    // stb_image_write sizes its buffers with int: keep the filtered scanlines
    // ((3 * width + 1) * height bytes) well below INT_MAX so nothing overflows.
    const std::int64_t raw_bytes = (std::int64_t{3} * image.width() + 1) * image.height();
    if (image.empty() || raw_bytes > std::int64_t{1} << 30) {
        throw std::runtime_error("cannot encode a " + std::to_string(image.width()) + "x" +
                                 std::to_string(image.height()) + " image as PNG (" +
                                 (image.empty() ? "it is empty" : "it is too large for the encoder") + ")");
    }
    // Color is three packed bytes, so the pixels are already the RGB rows stb wants:
    // no copy of the image (at 4096 x 4096 that is 50 MB).
    static_assert(sizeof(Color) == 3 && alignof(Color) == 1);
    const auto* rgb = reinterpret_cast<const unsigned char*>(image.pixels().data());
    std::string out;
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
    };
    // For a valid image, stb_image_write fails only when an allocation fails.
    if (!stbi_write_png_to_func(append, &out, image.width(), image.height(), 3, rgb, image.width() * 3)) {
        throw std::bad_alloc();
    }
    return out;
}

void write_png(const std::string& path, const Image& image) {
    const std::string bytes = encode_png(image);
    std::string temp = path + ".tmp.XXXXXX";
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) {
        throw std::runtime_error(path + ": cannot create a temporary file beside it: " + std::strerror(errno));
    }
    auto fail = [&](const char* what, int err) {
        ::close(fd);
        ::unlink(temp.c_str());
        throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
    };
    // mkstemp creates the file 0600; a render is an ordinary output file, so give
    // it the mode open(O_CREAT, 0666) would. The umask is read from
    // /proc/self/status rather than by setting it, which would race with other
    // threads creating files.
    const mode_t mask = current_umask();
    if (::fchmod(fd, 0666 & ~mask) != 0) fail("cannot set permissions", errno);
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail("cannot write", errno);
        if (n == 0) fail("cannot write", ENOSPC);  // no progress and no error: treat as a full disk
        done += static_cast<std::size_t>(n);
    }
    // Flush before the rename: otherwise a crash of the machine could leave the
    // new name pointing at a file whose blocks never reached the disk.
    if (::fsync(fd) != 0) fail("cannot flush to disk", errno);
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(temp.c_str());
        throw std::runtime_error(path + ": cannot close: " + std::strerror(err));
    }
    if (::rename(temp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(temp.c_str());
        throw std::runtime_error(path + ": cannot rename into place: " + std::strerror(err));
    }
}

}  // namespace raycaster
