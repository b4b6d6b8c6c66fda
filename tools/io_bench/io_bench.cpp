// io_bench: the measurements behind the I/O choices (docs/io.md), run by
// tools/io_benchmark. Not part of the library or its tests.
//
//   io_bench tile IN.png OUT.png W H      IN repeated to W x H, written by libstb (stb's defaults)
//   io_bench embed IN.png OUT.png W H     IN at the top-left of a W x H white (open) scene, likewise
//   io_bench decode [--reps N] FILE...    decode time per decoder: CSV on stdout
//   io_bench encode [--reps N] [--max-level L] FILE...
//                                         encode time and size per encoder and level (libdeflate's
//                                         0..L, default 12): CSV on stdout
//
// Decoders: raycaster's decode_png (structure checks + libspng into the Image's
// buffer), stb_image alone, libspng and libpng's simplified API, the last two
// into a caller's buffer. Encoders: libstb as Debian builds it (the baseline: its
// own deflate at level 8, its trial of five filters per row), raycaster's
// (stb_image_write compiled with libdeflate) with each row filter at kPngLevel and
// at each level with kPngFilter, and libspng (zlib, its own filter choice).
// Each time is the median of --reps runs after one unmeasured run; minflt is
// the median count of minor page faults per run (getrusage).
#ifdef RAYCASTER_HAVE_LIBPNG
#include <png.h>
#endif
#include <spng.h>
#include <stb_image.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "image_encode.hpp"
#include "raycaster/png.hpp"
#include "stb_default.hpp"

namespace {

using namespace raycaster;

std::vector<std::uint8_t> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

struct Timing {
    double median_ms = 0;
    long minflt = 0;
};

// One unmeasured run, then `reps` measured ones.
Timing measure(int reps, const std::function<void()>& run) {
    run();
    std::vector<double> ms;
    std::vector<long> faults;
    for (int r = 0; r < reps; ++r) {
        const long f0 = minor_faults();
        const auto t0 = std::chrono::steady_clock::now();
        run();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        faults.push_back(minor_faults() - f0);
    }
    std::sort(ms.begin(), ms.end());
    std::sort(faults.begin(), faults.end());
    return {ms[ms.size() / 2], faults[faults.size() / 2]};
}

std::string base_name(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// A W x H scene of `background` (RGB bytes) with pixel (x, y) = pixel(x, y) for
// x < cover_w, y < cover_h, written by libstb with its defaults.
template <class Pixel>
void write_scene(const std::string& out, int w, int h, unsigned char background, int cover_w, int cover_h,
                 Pixel&& pixel) {
    std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, background);
    for (int y = 0; y < cover_h; ++y)
        for (int x = 0; x < cover_w; ++x) {
            const Color c = pixel(x, y);
            unsigned char* p = &rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x) * 3];
            p[0] = c.r, p[1] = c.g, p[2] = c.b;
        }
    std::string png;
    if (!io_bench::stb_default_png(rgb.data(), w, h, png)) throw std::runtime_error("libstb failed to encode");
    std::ofstream(out, std::ios::binary) << png;
}

int tile(const std::string& in, const std::string& out, int w, int h) {
    const Image src = read_png(in, std::int64_t{1} << 40);
    write_scene(out, w, h, 0, w, h, [&](int x, int y) { return src.at(x % src.width(), y % src.height()); });
    return 0;
}

int embed(const std::string& in, const std::string& out, int w, int h) {
    const Image src = read_png(in, std::int64_t{1} << 40);
    if (src.width() > w || src.height() > h) throw std::runtime_error(in + " does not fit in the new size");
    write_scene(out, w, h, 255, src.width(), src.height(), [&](int x, int y) { return src.at(x, y); });
    return 0;
}

int decode(int reps, const std::vector<std::string>& files) {
    std::cout << "file,width,height,bytes,decoder,median_ms,minflt\n";
    for (const std::string& file : files) {
        const std::vector<std::uint8_t> bytes = read_bytes(file);
        const Image reference = decode_png(bytes, file, std::int64_t{1} << 40);
        const std::size_t rgb_size = reference.pixels().size() * 3;
        const auto* ref_rgb = reinterpret_cast<const unsigned char*>(reference.pixels().data());
        auto row = [&](const char* decoder, Timing t) {
            std::cout << base_name(file) << "," << reference.width() << "," << reference.height() << "," << bytes.size()
                      << "," << decoder << "," << t.median_ms << "," << t.minflt << "\n";
        };
        auto check = [&](const char* decoder, const unsigned char* rgb) {
            if (std::memcmp(rgb, ref_rgb, rgb_size) != 0) {
                throw std::runtime_error(file + ": " + decoder + " decodes other pixels than decode_png");
            }
        };
        row("raycaster decode_png", measure(reps, [&] { decode_png(bytes, file, std::int64_t{1} << 40); }));
        row("stb_image", measure(reps, [&] {
                int w, h, n;
                unsigned char* p = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 3);
                if (!p) throw std::runtime_error(file + ": stb_image failed");
                check("stb_image", p);
                stbi_image_free(p);
            }));
        row("libspng", measure(reps, [&] {
                spng_ctx* ctx = spng_ctx_new(0);
                std::size_t size = 0;
                if (spng_set_png_buffer(ctx, bytes.data(), bytes.size()) ||
                    spng_decoded_image_size(ctx, SPNG_FMT_RGB8, &size) || size != rgb_size) {
                    throw std::runtime_error(file + ": libspng cannot size the image");
                }
                std::vector<Color> px(reference.pixels().size());
                if (spng_decode_image(ctx, px.data(), size, SPNG_FMT_RGB8, 0)) {
                    throw std::runtime_error(file + ": libspng failed");
                }
                check("libspng", reinterpret_cast<const unsigned char*>(px.data()));
                spng_ctx_free(ctx);
            }));
#ifdef RAYCASTER_HAVE_LIBPNG
        row("libpng", measure(reps, [&] {
                png_image image{};
                image.version = PNG_IMAGE_VERSION;
                if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
                    throw std::runtime_error(file + ": libpng cannot read the header");
                }
                image.format = PNG_FORMAT_RGB;
                std::vector<Color> px(reference.pixels().size());
                if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) {
                    throw std::runtime_error(file + ": libpng failed");
                }
                check("libpng", reinterpret_cast<const unsigned char*>(px.data()));
            }));
#endif
    }
    return 0;
}

struct CountingSink final : detail::ByteSink {
    std::size_t bytes = 0;
    bool put(const void*, std::size_t size) override {
        bytes += size;
        return true;
    }
};

int encode(int reps, int max_level, const std::vector<std::string>& files) {
    std::cout << "file,width,height,encoder,level,bytes,median_ms,minflt\n";
    for (const std::string& file : files) {
        const Image image = read_png(file, std::int64_t{1} << 40);
        const auto* rgb = reinterpret_cast<const unsigned char*>(image.pixels().data());
        const int w = image.width(), h = image.height();
        auto row = [&](const char* encoder, int level, std::size_t size, Timing t) {
            std::cout << base_name(file) << "," << w << "," << h << "," << encoder << "," << level << "," << size << ","
                      << t.median_ms << "," << t.minflt << "\n";
        };
        std::string png;
        const Timing base = measure(reps, [&] {
            png.clear();
            if (!io_bench::stb_default_png(rgb, w, h, png)) throw std::runtime_error("libstb failed");
        });
        row("libstb (stb deflate)", 8, png.size(), base);
        // stb's per-row trial (-1) and each forced filter, at the library's level.
        for (int filter = -1; filter <= 4; ++filter) {
            CountingSink sink;
            detail::set_png_filter_for_measurement(filter);
            const Timing t = measure(reps, [&] {
                sink.bytes = 0;
                detail::encode_to(image, ImageFormat::png, sink, kPngLevel);
            });
            detail::set_png_filter_for_measurement(kPngFilter);
            const std::string name = filter < 0 ? std::string("raycaster: stb's trial of 5 filters per row")
                                                : "raycaster: filter " + std::to_string(filter) + " on every row";
            row(name.c_str(), kPngLevel, sink.bytes, t);
        }
        for (int level = 0; level <= max_level; ++level) {
            CountingSink sink;
            const Timing t = measure(reps, [&] {
                sink.bytes = 0;
                detail::encode_to(image, ImageFormat::png, sink, level);
            });
            row("raycaster: its filter + libdeflate level", level, sink.bytes, t);
        }
        for (int level : {1, 6, 9}) {
            std::size_t size = 0;
            const Timing t = measure(reps, [&] {
                spng_ctx* ctx = spng_ctx_new(SPNG_CTX_ENCODER);
                spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1);
                spng_set_option(ctx, SPNG_IMG_COMPRESSION_LEVEL, level);
                spng_ihdr ihdr{};
                ihdr.width = static_cast<std::uint32_t>(w);
                ihdr.height = static_cast<std::uint32_t>(h);
                ihdr.bit_depth = 8;
                ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
                spng_set_ihdr(ctx, &ihdr);
                if (spng_encode_image(ctx, rgb, image.pixels().size() * 3, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE)) {
                    throw std::runtime_error("libspng failed to encode");
                }
                int error = 0;
                void* out = spng_get_png_buffer(ctx, &size, &error);
                std::free(out);
                spng_ctx_free(ctx);
            });
            row("libspng (zlib)", level, size, t);
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        std::vector<std::string> args(argv + 1, argv + argc);
        if (args.size() == 5 && (args[0] == "tile" || args[0] == "embed")) {
            const auto make = args[0] == "tile" ? tile : embed;
            return make(args[1], args[2], std::stoi(args[3]), std::stoi(args[4]));
        }
        if (args.size() >= 2 && (args[0] == "decode" || args[0] == "encode")) {
            int reps = 5, max_level = 12;
            std::vector<std::string> files;
            for (std::size_t i = 1; i < args.size(); ++i) {
                if (args[i] == "--reps" && i + 1 < args.size()) {
                    reps = std::stoi(args[++i]);
                } else if (args[i] == "--max-level" && i + 1 < args.size()) {
                    max_level = std::stoi(args[++i]);
                } else {
                    files.push_back(args[i]);
                }
            }
            return args[0] == "decode" ? decode(reps, files) : encode(reps, max_level, files);
        }
        std::cerr << "usage: io_bench tile|embed IN.png OUT.png W H | decode [--reps N] FILE... | "
                     "encode [--reps N] [--max-level L] FILE...\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "io_bench: " << e.what() << "\n";
        return 1;
    }
}
