#include "raycaster/png.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include <stb_image.h>
#include <stb_image_write.h>

namespace raycaster {
namespace {

struct StbFree {
    void operator()(unsigned char* p) const { stbi_image_free(p); }
};

std::string reason() {
    const char* r = stbi_failure_reason();
    return r ? r : "unknown decoder error";
}

}  // namespace

Image decode_png(std::span<const std::uint8_t> bytes, const std::string& source, std::int64_t max_pixels) {
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        throw std::invalid_argument(source + ": file too large to decode");
    }
    const int length = static_cast<int>(bytes.size());
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes.data(), length, &w, &h, &channels)) {
        throw std::invalid_argument(source + ": not a readable image: " + reason());
    }
    const std::int64_t pixels = std::int64_t{w} * std::int64_t{h};
    if (w <= 0 || h <= 0) {
        throw std::invalid_argument(source + ": image is " + std::to_string(w) + "x" + std::to_string(h) +
                                    ", it must have at least one pixel");
    }
    if (pixels > max_pixels) {
        throw std::invalid_argument(source + ": image is " + std::to_string(w) + "x" + std::to_string(h) + " = " +
                                    std::to_string(pixels) + " pixels, above the limit of " +
                                    std::to_string(max_pixels));
    }
    std::unique_ptr<unsigned char, StbFree> data(stbi_load_from_memory(bytes.data(), length, &w, &h, &channels, 3));
    if (!data) throw std::invalid_argument(source + ": cannot decode image: " + reason());
    std::vector<Color> px(static_cast<std::size_t>(pixels));
    for (std::size_t i = 0; i < px.size(); ++i) {
        px[i] = {data.get()[3 * i], data.get()[3 * i + 1], data.get()[3 * i + 2]};
    }
    return Image(w, h, std::move(px));
}

Image read_png(const std::string& path, std::int64_t max_pixels) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw std::invalid_argument(path + ": no such file");
    if (std::filesystem::is_directory(status)) throw std::invalid_argument(path + ": is a directory, not a PNG file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::invalid_argument(path + ": cannot open: " + std::strerror(errno));
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw std::invalid_argument(path + ": cannot read");
    return decode_png(bytes, path, max_pixels);
}

std::string encode_png(const Image& image) {
    std::string out;
    std::vector<unsigned char> rgb(image.pixels().size() * 3);
    for (std::size_t i = 0; i < image.pixels().size(); ++i) {
        rgb[3 * i] = image.pixels()[i].r;
        rgb[3 * i + 1] = image.pixels()[i].g;
        rgb[3 * i + 2] = image.pixels()[i].b;
    }
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
    };
    if (image.empty() ||
        !stbi_write_png_to_func(append, &out, image.width(), image.height(), 3, rgb.data(), image.width() * 3)) {
        throw std::runtime_error("cannot encode a " + std::to_string(image.width()) + "x" +
                                 std::to_string(image.height()) + " image as PNG");
    }
    return out;
}

void write_png(const std::string& path, const Image& image) {
    const std::string bytes = encode_png(image);
    std::string temp = path + ".tmp.XXXXXX";
    const int fd = mkstemp(temp.data());
    if (fd < 0) throw std::runtime_error(path + ": cannot create a file there: " + std::strerror(errno));
    auto fail = [&](const char* what) {
        const int err = errno;
        ::close(fd);
        ::unlink(temp.c_str());
        throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
    };
    const mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd, 0666 & ~mask) != 0) fail("cannot set permissions");
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail("cannot write");
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) fail("cannot flush");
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
