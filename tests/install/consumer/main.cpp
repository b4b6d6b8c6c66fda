// Renders a 3x3 scene through an installed raycaster and checks four pixels.
// Exit 0 when they are as worked out below, 1 otherwise (naming the pixel).
#include <raycaster/raycaster.hpp>

#include <cstdio>
#include <vector>

int main() {
    using raycaster::Color;
    // A white 3x3 scene with a solid bottom-right pixel, lit by a red light of
    // strength 1 at (0, 0). By the course rules:
    //   (0,0): d^2 = 0, k = 1: (255, 0, 0), shaded by white: (255, 0, 0).
    //   (1,0): d^2 = 1, k = float(exp(-1)) = 0.36787945, 255 k = 93.8 -> 93: (93, 0, 0).
    //   (1,1): d^2 = 2, next to the light so lit; k = float(exp(-2)) = 0.13533528,
    //          255 k = 34.5 -> 34: (34, 0, 0).
    //   (2,2): solid: black.
    raycaster::Image scene(3, 3, raycaster::kWhite);
    scene.at(2, 2) = raycaster::kBlack;
    const std::vector<raycaster::Light> lights{{Color{255, 0, 0}, 1.0, {0, 0}}};
    const raycaster::Image out = raycaster::raycast_parallel_columns(scene, lights, 2);

    struct Expect {
        int x, y;
        Color color;
    };
    const Expect expected[] = {{0, 0, {255, 0, 0}}, {1, 0, {93, 0, 0}}, {1, 1, {34, 0, 0}}, {2, 2, {0, 0, 0}}};
    int failures = 0;
    for (const Expect& e : expected) {
        const Color got = out.at(e.x, e.y);
        if (!(got == e.color)) {
            std::fprintf(stderr, "pixel (%d, %d): expected (%d, %d, %d), got (%d, %d, %d)\n", e.x, e.y, e.color.r,
                         e.color.g, e.color.b, got.r, got.g, got.b);
            ++failures;
        }
    }
    if (failures == 0) std::printf("raycaster consumer: 4 pixels as expected\n");
    return failures == 0 ? 0 : 1;
}
