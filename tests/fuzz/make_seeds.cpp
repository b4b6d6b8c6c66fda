// Writes the fuzzers' seed corpora: small PNGs of every colour type and bit
// depth (tests/fuzz/png_bytes.hpp, stored deflate; one from encode_png, with
// real compression and filters) and lights files, valid and almost valid.
// Usage: make_fuzz_seeds <corpus_png dir> <corpus_lights dir>
// The committed corpora were made with it; rerun it only to change them.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "png_bytes.hpp"
#include "raycaster/png.hpp"

namespace {

using raycaster::testing::make_png;
using raycaster::testing::PngColor;

void write(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    if (!out) std::fprintf(stderr, "cannot write %s\n", path.c_str());
}

// w * h * channels samples counting up (mod 2^depth), so no two neighbours match.
std::vector<std::uint16_t> ramp(int w, int h, PngColor type, int depth) {
    std::vector<std::uint16_t> s(static_cast<std::size_t>(w * h * raycaster::testing::png_channels(type)));
    const unsigned mod = depth == 16 ? 65536u : 1u << depth;
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<std::uint16_t>((i * 2654435761u) % mod);
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s <corpus_png dir> <corpus_lights dir>\n", argv[0]);
        return 2;
    }
    const std::string png = std::string(argv[1]) + "/";
    write(png + "grey8.png", make_png(4, 3, 8, PngColor::grey, ramp(4, 3, PngColor::grey, 8)));
    write(png + "grey1.png", make_png(9, 2, 1, PngColor::grey, ramp(9, 2, PngColor::grey, 1)));
    write(png + "grey2.png", make_png(5, 2, 2, PngColor::grey, ramp(5, 2, PngColor::grey, 2)));
    write(png + "grey4.png", make_png(3, 3, 4, PngColor::grey, ramp(3, 3, PngColor::grey, 4)));
    write(png + "grey16.png", make_png(2, 2, 16, PngColor::grey, ramp(2, 2, PngColor::grey, 16)));
    write(png + "grey_alpha8.png", make_png(3, 2, 8, PngColor::grey_alpha, ramp(3, 2, PngColor::grey_alpha, 8)));
    write(png + "grey_alpha16.png", make_png(2, 2, 16, PngColor::grey_alpha, ramp(2, 2, PngColor::grey_alpha, 16)));
    write(png + "rgb8.png", make_png(3, 2, 8, PngColor::rgb, ramp(3, 2, PngColor::rgb, 8)));
    write(png + "rgb16.png", make_png(2, 3, 16, PngColor::rgb, ramp(2, 3, PngColor::rgb, 16)));
    write(png + "rgba8.png", make_png(2, 2, 8, PngColor::rgba, ramp(2, 2, PngColor::rgba, 8)));
    write(png + "rgba16.png", make_png(2, 1, 16, PngColor::rgba, ramp(2, 1, PngColor::rgba, 16)));
    write(png + "palette8.png",
          make_png(4, 2, 8, PngColor::palette, {0, 1, 2, 3, 3, 2, 1, 0}, {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 9, 9}}));
    write(png + "palette2.png", make_png(5, 1, 2, PngColor::palette, {0, 1, 2, 1, 0}, {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}));
    // Real deflate (fixed and dynamic Huffman codes) and PNG filters, from encode_png
    // (stb_image_write's filters, libdeflate).
    raycaster::Image img(17, 9, raycaster::Color{30, 60, 90});
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 17; ++x)
            if ((x * y) % 5 == 0) img.at(x, y) = {static_cast<std::uint8_t>(x * 15), static_cast<std::uint8_t>(y * 28), 0};
    write(png + "compressed_rgb8.png", raycaster::encode_png(img));

    const std::string lights = std::string(argv[2]) + "/";
    write(lights + "one.json", R"({"lights": [{"x": 8, "y": 2, "color": [255, 255, 255], "strength": 50.0}]})");
    write(lights + "hex.json", R"({"lights": [{"x": 0, "y": 0, "color": "#ff8000", "strength": 1e6}]})");
    write(lights + "two.json",
          R"({"lights": [{"x": 15, "y": 8, "color": [1, 2, 3], "strength": 0.25},)"
          R"( {"strength": 7, "color": "#ABCDEF", "y": 3, "x": 4}]})");
    write(lights + "empty.json", R"({"lights": []})");
    write(lights + "radius.json", R"({"lights": [{"x": 2, "y": 3, "color": [9, 8, 7], "strength": 20, "radius": 1.5}]})");
    write(lights + "unknown_key.json", R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strenght": 2}]})");
    write(lights + "float_x.json", R"({"lights": [{"x": 1.5, "y": 1, "color": [0, 0, 0], "strength": 2}]})");
    write(lights + "bad_color.json", R"({"lights": [{"x": 1, "y": 1, "color": [0, 256, 0], "strength": 2}]})");
    write(lights + "outside.json", R"({"lights": [{"x": 100, "y": 1, "color": "#000000", "strength": 2}]})");
    return 0;
}
