// Writing renders: stb_image_write, compiled here, with libdeflate as its PNG
// deflate (STBIW_ZLIB_COMPRESS) and CRC-32 (STBIW_CRC32). stb's own deflate took
// a third of the whole process on an 8192 x 8192 render (issue 13); libdeflate's
// is several times faster at the same or a smaller size (docs/io.md, written by
// tools/io_benchmark). Its functions are static to this file, so they never clash
// with the libstb shared library that the decoder comes from.
#include "image_encode.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include <libdeflate.h>

#include "raycaster/zeroed_array.hpp"

namespace raycaster::detail {
namespace {

// The level of the encode running on this thread (encode_to sets it): stb passes
// its own global level to the hook, and a global would race between threads.
thread_local int t_png_level = kPngLevel;

// stb_image_write's and libdeflate's allocations (STBIW_MALLOC and friends,
// libdeflate_set_memory_allocator), from zeroed_array.hpp's blocks: the rows stb
// filters for an 8192 x 8192 PNG are a 200 MB buffer that malloc took 49,000
// page faults to fill (issue 13), huge pages a hundred; libdeflate's compressor
// (660 KB at level 6) took 160 faults of 11 us on every run of the CLI. Each
// block carries its size in front, since both free without one.
constexpr std::size_t kHeader = 16;  // keeps malloc's alignment

void* stb_malloc(std::size_t size) noexcept {
    if (size > SIZE_MAX - kHeader) return nullptr;
    try {
        auto* base = static_cast<unsigned char*>(allocate_uninitialized(size + kHeader));
        std::memcpy(base, &size, sizeof size);
        return base + kHeader;
    } catch (const std::bad_alloc&) {
        return nullptr;
    }
}

void stb_free(void* p) noexcept {
    if (!p) return;
    unsigned char* base = static_cast<unsigned char*>(p) - kHeader;
    std::size_t size = 0;
    std::memcpy(&size, base, sizeof size);
    free_zeroed(base, size + kHeader);
}

// (stb uses it only in its own deflate, which this build replaces.)
[[maybe_unused]] void* stb_realloc_sized(void* p, std::size_t old_size, std::size_t new_size) noexcept {
    void* q = stb_malloc(new_size);
    if (q && p) std::memcpy(q, p, std::min(old_size, new_size));
    if (q) stb_free(p);
    return q;
}

// stb_image_write's hook: a zlib stream of `data`, allocated with stb_malloc (stb
// frees it with stb_free), or null when memory runs out.
unsigned char* deflate_for_stb(const unsigned char* data, int size, int* out_size, int /*stb_level*/) {
    struct Free {
        void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
    };
    const std::unique_ptr<libdeflate_compressor, Free> compressor(libdeflate_alloc_compressor(t_png_level));
    if (!compressor) return nullptr;
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor.get(), static_cast<std::size_t>(size));
    // The bound is about the input's size; only the pages the output reaches are
    // ever touched, so a mostly black render does not fault in the rest.
    auto* out = static_cast<unsigned char*>(stb_malloc(bound));
    if (!out) return nullptr;
    const std::size_t n = libdeflate_zlib_compress(compressor.get(), data, static_cast<std::size_t>(size), out, bound);
    if (n == 0 || n > static_cast<std::size_t>(INT32_MAX)) {  // cannot happen within the bound
        stb_free(out);
        return nullptr;
    }
    *out_size = static_cast<int>(n);
    return out;
}

unsigned int crc_for_stb(const unsigned char* data, int size) {
    return static_cast<unsigned int>(libdeflate_crc32(0, data, static_cast<std::size_t>(size)));
}

}  // namespace
}  // namespace raycaster::detail

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#define STBIW_ZLIB_COMPRESS raycaster::detail::deflate_for_stb
#define STBIW_CRC32 raycaster::detail::crc_for_stb
#define STBIW_MALLOC(size) raycaster::detail::stb_malloc(size)
#define STBIW_REALLOC_SIZED(p, old_size, new_size) raycaster::detail::stb_realloc_sized(p, old_size, new_size)
#define STBIW_FREE(p) raycaster::detail::stb_free(p)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace raycaster {
namespace detail {

// stb's filter setting, set once before main (encodes on any thread read it).
[[maybe_unused]] const bool kPngFilterSet = (stbi_write_force_png_filter = kPngFilter, true);

// libdeflate 1.14's allocator is process-wide: set once, before main (so before
// any thread can call libdeflate), for every libdeflate object the process makes.
// A program that links this library and also uses libdeflate itself gets these
// blocks too (huge pages from 64 KiB up); it must not free, after this point, a
// libdeflate object it allocated before it. (libdeflate 1.19 has per-compressor
// allocators; Debian 12 ships 1.14.)
[[maybe_unused]] const bool kDeflateAllocatorSet =
    (libdeflate_set_memory_allocator(stb_malloc, stb_free), true);

void set_png_filter_for_measurement(int filter) { stbi_write_force_png_filter = filter; }

bool encode_to(const Image& image, ImageFormat format, ByteSink& sink, int png_level) {
    const std::int64_t w = image.width(), h = image.height();
    const std::string what = std::to_string(w) + "x" + std::to_string(h) + " image as " +
                             std::string(format_name(format));
    if (image.empty()) throw std::runtime_error("cannot encode a " + what + " (it is empty)");
    // stb_image_write sizes its buffers with int; TGA and JPEG store each side in
    // 16 bits; a BMP file's size is a 32-bit field.
    bool fits = true;
    switch (format) {
        case ImageFormat::png: fits = (3 * w + 1) * h <= std::int64_t{1} << 30; break;
        case ImageFormat::bmp: fits = (3 * w + 3) / 4 * 4 * h <= std::int64_t{1} << 31; break;
        case ImageFormat::tga:
        case ImageFormat::jpg: fits = w <= 65535 && h <= 65535; break;
    }
    if (!fits) throw std::runtime_error("cannot encode a " + what + " (it is too large for the format)");
    if (png_level < 0 || png_level > 12) {
        throw std::invalid_argument("PNG level must be 0-12, got " + std::to_string(png_level));
    }

    // Color is three packed bytes, so the pixels are already the RGB rows stb
    // wants: no copy of the image (at 8192 x 8192 that is 200 MB).
    static_assert(sizeof(Color) == 3 && alignof(Color) == 1);
    const auto* rgb = reinterpret_cast<const unsigned char*>(image.pixels().data());
    struct Context {
        ByteSink& sink;
        bool ok = true;
    } context{sink};
    auto put = [](void* c, void* data, int size) {
        auto& ctx = *static_cast<Context*>(c);
        if (ctx.ok) ctx.ok = ctx.sink.put(data, static_cast<std::size_t>(size));
    };
    const int width = image.width(), height = image.height();
    int done = 0;
    switch (format) {
        case ImageFormat::png:
            t_png_level = png_level;
            done = stbi_write_png_to_func(put, &context, width, height, 3, rgb, width * 3);
            break;
        case ImageFormat::bmp: done = stbi_write_bmp_to_func(put, &context, width, height, 3, rgb); break;
        case ImageFormat::tga: done = stbi_write_tga_to_func(put, &context, width, height, 3, rgb); break;
        case ImageFormat::jpg: done = stbi_write_jpg_to_func(put, &context, width, height, 3, rgb, kJpegQuality); break;
    }
    // For a valid image, stb_image_write fails only when an allocation fails.
    if (!done) throw std::bad_alloc();
    return context.ok;
}

}  // namespace detail

namespace {

struct StringSink final : detail::ByteSink {
    std::string bytes;
    bool put(const void* data, std::size_t size) override {
        bytes.append(static_cast<const char*>(data), size);
        return true;
    }
};

// Writes to a file descriptor through a buffer: stb hands over a PNG in one
// piece but BMP, TGA and JPEG a few bytes at a time. Keeps the first errno.
class FdSink final : public detail::ByteSink {
public:
    explicit FdSink(int fd) : fd_(fd) {}
    bool put(const void* data, std::size_t size) override {
        if (error_ != 0) return false;
        const auto* p = static_cast<const char*>(data);
        if (used_ + size <= sizeof buffer_) {
            std::memcpy(buffer_ + used_, p, size);
            used_ += size;
            return true;
        }
        return flush() && write_all(p, size);
    }
    bool flush() {
        const bool ok = error_ == 0 && write_all(buffer_, used_);
        used_ = 0;
        return ok;
    }
    int error() const { return error_; }

private:
    bool write_all(const char* p, std::size_t size) {
        while (size > 0) {
            const ssize_t n = ::write(fd_, p, size);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                error_ = n < 0 ? errno : ENOSPC;  // no progress and no error: treat as a full disk
                return false;
            }
            p += n;
            size -= static_cast<std::size_t>(n);
        }
        return true;
    }

    int fd_;
    int error_ = 0;
    std::size_t used_ = 0;
    char buffer_[1 << 16];
};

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

ImageFormat format_for_path(std::string_view path) {
    const std::size_t slash = path.find_last_of('/');
    const std::string_view name = slash == std::string_view::npos ? path : path.substr(slash + 1);
    const std::size_t dot = name.find_last_of('.');
    if (dot == std::string_view::npos || dot == 0) {
        throw std::invalid_argument(std::string(path) +
                                    ": the output has no extension (expected .png, .bmp, .tga, .jpg or .jpeg)");
    }
    std::string ext(name.substr(dot));
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png") return ImageFormat::png;
    if (ext == ".bmp") return ImageFormat::bmp;
    if (ext == ".tga") return ImageFormat::tga;
    if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::jpg;
    throw std::invalid_argument(std::string(path) + ": unknown output extension '" + std::string(name.substr(dot)) +
                                "' (expected .png, .bmp, .tga, .jpg or .jpeg)");
}

std::string_view format_name(ImageFormat format) {
    switch (format) {
        case ImageFormat::png: return "PNG";
        case ImageFormat::bmp: return "BMP";
        case ImageFormat::tga: return "TGA";
        case ImageFormat::jpg: return "JPEG";
    }
    return "unknown";
}

std::string encode_image(const Image& image, ImageFormat format) {
    StringSink sink;
    detail::encode_to(image, format, sink);
    return std::move(sink.bytes);
}

void write_image(const std::string& path, const Image& image) { write_image(path, image, format_for_path(path)); }

void write_image(const std::string& path, const Image& image, ImageFormat format) {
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
    const auto sink = std::make_unique<FdSink>(fd);
    bool written = false;
    try {
        written = detail::encode_to(image, format, *sink) && sink->flush();
    } catch (...) {  // the encoder refused the image or ran out of memory
        ::close(fd);
        ::unlink(temp.c_str());
        throw;
    }
    if (!written) fail("cannot write", sink->error());
    // No fsync: the rename already makes the output atomic for every reader and
    // against this process dying, which is what a render needs; durability
    // against a crash of the machine is left to the file system, as compilers and
    // image tools leave it. On ext4 the fsync was 2-15 ms, most of the whole
    // process for a 400 x 400 render (issue 13).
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
