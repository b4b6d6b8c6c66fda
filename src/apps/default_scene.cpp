#include "apps/default_scene.hpp"

namespace raycaster::apps {

Image default_scene() {
    constexpr int w = 320, h = 200;
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool tile = ((x / 16) + (y / 16)) % 2 == 0;
            img.at(x, y) = tile ? Color{235, 228, 214} : Color{214, 206, 190};
        }
    }
    auto wall = [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) img.at(x, y) = kBlack;
    };
    wall(0, 0, w, 4);  // outer walls
    wall(0, h - 4, w, h);
    wall(0, 0, 4, h);
    wall(w - 4, 0, w, h);
    wall(180, 0, 184, 80);  // the wall between the rooms, with a doorway
    wall(180, 112, 184, h);
    for (int i = 0; i < 4; ++i) wall(40 + 36 * i, 130, 48 + 36 * i, 138);  // pillars
    for (int i = 0; i < 60; ++i) wall(220 + i, 40 + i, 223 + i, 42 + i);  // a diagonal wall
    return img;
}

std::vector<Light> default_lights() {
    return {
        {{255, 200, 120}, 6000.0, {60, 60}},
        {{120, 180, 255}, 5000.0, {140, 170}},
        {{255, 90, 200}, 4000.0, {280, 60}},
        {{140, 255, 140}, 3000.0, {240, 160}},
    };
}

}  // namespace raycaster::apps
