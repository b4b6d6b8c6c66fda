// Helpers shared by the tests: locating ../shared, comparing images with a
// useful message.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

#include "raycaster/image.hpp"

namespace raycaster::testing {

// The shared ground-truth folder: $RAYCASTER_SHARED_DIR, else the folder CMake
// saw beside the source tree. Empty when neither exists.
inline std::optional<std::filesystem::path> shared_dir() {
    if (const char* env = std::getenv("RAYCASTER_SHARED_DIR"); env && *env) {
        if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
        return std::nullopt;
    }
#ifdef RAYCASTER_DEFAULT_SHARED_DIR
    if (std::filesystem::is_directory(RAYCASTER_DEFAULT_SHARED_DIR)) {
        return std::filesystem::path(RAYCASTER_DEFAULT_SHARED_DIR);
    }
#endif
    return std::nullopt;
}

inline std::string describe(Color c) {
    std::ostringstream out;
    out << "(" << int{c.r} << ", " << int{c.g} << ", " << int{c.b} << ")";
    return out.str();
}

// Succeeds when the images are equal; otherwise names the size mismatch or the
// number of differing pixels and the first one, with both values.
inline ::testing::AssertionResult same_image(const Image& expected, const Image& actual) {
    if (expected.width() != actual.width() || expected.height() != actual.height()) {
        return ::testing::AssertionFailure() << "size: expected " << expected.width() << "x" << expected.height()
                                             << ", got " << actual.width() << "x" << actual.height();
    }
    long differing = 0;
    int fx = -1, fy = -1;
    for (int y = 0; y < expected.height(); ++y) {
        for (int x = 0; x < expected.width(); ++x) {
            if (expected.at(x, y) != actual.at(x, y)) {
                if (differing++ == 0) fx = x, fy = y;
            }
        }
    }
    if (differing == 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << differing << " pixel(s) differ; first at (" << fx << ", " << fy
                                         << "): expected " << describe(expected.at(fx, fy)) << ", got "
                                         << describe(actual.at(fx, fy));
}

}  // namespace raycaster::testing
