// Helpers shared by the tests: locating ../shared, comparing images with a
// useful message.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstdlib>
#include <filesystem>
#include <vector>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/render.hpp"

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

// Where shared_dir() looks first: $RAYCASTER_SHARED_DIR, else CMake's default.
inline std::string shared_dir_sought() {
    if (const char* env = std::getenv("RAYCASTER_SHARED_DIR"); env && *env) return env;
#ifdef RAYCASTER_DEFAULT_SHARED_DIR
    return RAYCASTER_DEFAULT_SHARED_DIR;
#else
    return "../shared";
#endif
}

// True when the environment says this is a CI run (CI=true, as .ci/run and most
// CI services set it): there, missing ground truth is a failure, not a skip.
inline bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

// The folder `name` inside the shared folder, if it exists. Otherwise it reports
// the folder it looked for, naming `what` went unchecked: a failure under CI=true,
// a skip elsewhere. Use as
//     const auto dir = testing::shared_subdir("course", "course references");
//     if (!dir) return;
inline std::optional<std::filesystem::path> shared_subdir(const std::string& name, const std::string& what) {
    if (const auto shared = shared_dir(); shared && std::filesystem::is_directory(*shared / name)) {
        return *shared / name;
    }
    const std::string folder = (std::filesystem::path(shared_dir_sought()) / name).string();
    if (in_ci()) {
        ADD_FAILURE() << "CI=true and the shared folder " << folder << " is missing (set RAYCASTER_SHARED_DIR): "
                      << what << " not checked";
    } else {
        // GTEST_SKIP returns from the function it is in: here, the lambda.
        [&] {
            GTEST_SKIP() << "shared folder " << folder << " not found (set RAYCASTER_SHARED_DIR; under CI=true "
                         << "this fails): " << what << " not checked";
        }();
    }
    return std::nullopt;
}

// A fresh folder under the system's temporary directory, removed with everything
// in it when the object goes away.
class TempDir {
public:
    TempDir() {
        static int counter = 0;
        path_ = std::filesystem::temp_directory_path() /
                ("raycaster_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::string operator/(const std::string& name) const { return (path_ / name).string(); }
    // The names of the folder's entries, sorted.
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(path_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    std::filesystem::path path_;
};

// The message of the std::invalid_argument that `f` throws ("" if it throws none).
template <class F>
std::string invalid_argument_message(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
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

// The unpruned reference path walks every (pixel, light) pair: every pair of the
// image is considered, none is culled, skipped as saturated or decided by a
// shortcut (clear box, shadow map); each open pair is either in the light's 3x3
// block (lit as adjacent) or walked. Counted here from the scene, with rule 1
// (r + g + b < 10) and the 3x3 rule written out.
inline ::testing::AssertionResult walked_every_pair(const RenderStats& st, const Image& scene,
                                             const std::vector<Light>& lights) {
    std::uint64_t pairs = 0, solid = 0, adjacent = 0;
    for (const Light& l : lights) {
        for (int y = 0; y < scene.height(); ++y) {
            for (int x = 0; x < scene.width(); ++x) {
                ++pairs;
                if (int{scene.at(x, y).r} + scene.at(x, y).g + scene.at(x, y).b < 10) {
                    ++solid;
                } else if (std::abs(l.position.x - x) <= 1 && std::abs(l.position.y - y) <= 1) {
                    ++adjacent;
                }
            }
        }
    }
    const std::uint64_t walks = pairs - solid - adjacent;
    if (st.pairs_considered == pairs && st.obstacle_pixels == solid && st.adjacent == adjacent && st.walks == walks &&
        st.culled_by_radius == 0 && st.saturated == 0 && st.clear_boxes == 0 && st.sweep_steps == 0 &&
        st.sweep_cells == 0) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "unpruned path: expected pairs " << pairs << ", solid " << solid
                                         << ", adjacent " << adjacent << ", walks " << walks
                                         << " and no culled, saturated or clear-box pairs and no sweep; got pairs "
                                         << st.pairs_considered << ", solid " << st.obstacle_pixels << ", adjacent "
                                         << st.adjacent << ", walks " << st.walks << ", culled " << st.culled_by_radius
                                         << ", saturated " << st.saturated << ", clear " << st.clear_boxes
                                         << ", sweep steps " << st.sweep_steps << ", sweep cells " << st.sweep_cells;
}

}  // namespace raycaster::testing
