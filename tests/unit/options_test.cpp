// RenderOptions can only be built by naming its fields (issue 11: positional
// braces let a `false` meant for prune land in column_chunk, and nothing warned).
// The guard is the NamedFieldsOnly first member (render.hpp); the checks below
// say, at compile time, which spellings it rejects, and the runtime tests that
// designated initialisation still reaches every field. tests/options/ compiles a
// positional spelling with the real compiler and expects the error.
#include <gtest/gtest.h>

#include <functional>

#include "raycaster/render.hpp"

namespace raycaster {
namespace {

template <class... Args>
concept BraceInitializable = requires(Args... args) { RenderOptions{args...}; };
template <class... Args>
concept ParenInitializable = requires(Args... args) { RenderOptions(args...); };

// Positional braces, of any length, and C++20's parenthesised aggregate
// initialisation are rejected (skipping the guard with {} is checked in
// tests/options/: a non-dependent requires cannot hold an ill-formed expression).
static_assert(!BraceInitializable<Engine>);
static_assert(!BraceInitializable<Engine, int>);
static_assert(!BraceInitializable<Engine, int, int>);
static_assert(!BraceInitializable<Engine, int, bool>);
static_assert(!BraceInitializable<Engine, int, int, bool>);
static_assert(!ParenInitializable<Engine, int>);
static_assert(!ParenInitializable<Engine, int, int, bool>);
// What remains: default, empty braces, copies.
static_assert(BraceInitializable<>);
static_assert(BraceInitializable<RenderOptions>);
static_assert(std::is_default_constructible_v<RenderOptions>);
static_assert(std::is_copy_constructible_v<RenderOptions> && std::is_copy_assignable_v<RenderOptions>);
// The guard costs no space: the same fields without it take as much.
struct SameFieldsUnguarded {
    Engine engine;
    int max_threads;
    int column_chunk;
    bool prune;
    Visibility visibility;
    Shading shading;
    int samples;
    std::function<void(double)> progress;
};
static_assert(sizeof(RenderOptions) == sizeof(SameFieldsUnguarded));

TEST(RenderOptionsGuard, DesignatedInitializersSetExactlyTheNamedFields) {
    const RenderOptions o{.engine = Engine::columns, .max_threads = 3, .column_chunk = 5, .prune = false};
    EXPECT_EQ(o.engine, Engine::columns);
    EXPECT_EQ(o.max_threads, 3);
    EXPECT_EQ(o.column_chunk, 5);
    EXPECT_FALSE(o.prune);
    // The fields not named keep their defaults.
    EXPECT_EQ(o.visibility, Visibility::course);
    EXPECT_EQ(o.shading, Shading::course);
    EXPECT_EQ(o.samples, 1);
}

TEST(RenderOptionsGuard, PruneNamedAloneLeavesColumnChunkAtItsDefault) {
    // The spelling that went wrong before: engine, threads and prune.
    const RenderOptions o{.engine = Engine::sequential, .max_threads = 1, .prune = false};
    EXPECT_FALSE(o.prune);
    EXPECT_EQ(o.column_chunk, kDefaultColumnChunk);
}

TEST(RenderOptionsGuard, DefaultsAreTheCourseModelOnOneThread) {
    const RenderOptions o{};
    EXPECT_EQ(o.engine, Engine::sequential);
    EXPECT_EQ(o.max_threads, 1);
    EXPECT_EQ(o.column_chunk, kDefaultColumnChunk);
    EXPECT_TRUE(o.prune);
    EXPECT_TRUE(o.course_model());
}

}  // namespace
}  // namespace raycaster
