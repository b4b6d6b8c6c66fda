// The lights file format (light.hpp): what parses, what is refused, and that
// every refusal names the file, the light's index, the field and the value.
//
// Expected messages are written out in full from light.hpp's rules, so a change
// of wording shows up here; expected values are the JSON's own numbers.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

#include "test_support.hpp"

namespace raycaster {
namespace {

using testing::invalid_argument_message;
using testing::TempDir;
namespace fs = std::filesystem;

std::vector<Light> parse(const std::string& text) { return parse_lights_json(text, "l.json"); }

// The message of the std::invalid_argument that parsing `text` throws ("" if none).
std::string refusal(const std::string& text) {
    try {
        parse(text);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

// {"lights": [<one light with `field` set to `value`, the others valid>]}.
std::string with_field(const std::string& field, const std::string& value) {
    std::string x = "3", y = "4", color = "[10, 20, 30]", strength = "50";
    if (field == "x") x = value;
    if (field == "y") y = value;
    if (field == "color") color = value;
    if (field == "strength") strength = value;
    return R"({"lights": [{"x": )" + x + R"(, "y": )" + y + R"(, "color": )" + color + R"(, "strength": )" +
           strength + "}]}";
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// ---- What parses ------------------------------------------------------------------------

TEST(LightsJson, RadiusFromZeroTo65536) {
    const std::string light = R"({"lights": [{"x": 1, "y": 1, "color": [9, 9, 9], "strength": 5, "radius": )";
    EXPECT_EQ(parse(light + "0}]}")[0].radius, 0.0);
    EXPECT_EQ(parse(light + "65536}]}")[0].radius, 65536.0);
    for (const char* bad : {"-1", "65536.5", "1e6", "\"2\""}) {
        SCOPED_TRACE(bad);
        try {
            parse(light + bad + "}]}");
            ADD_FAILURE() << "radius " << bad << " was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_TRUE(starts_with(e.what(), "l.json: light 0: \"radius\" must be a number from 0 to 65536"))
                << e.what();
        }
    }
}

TEST(LightsJson, ParsesEveryField) {
    const auto lights = parse(R"({"lights": [{"x": 8, "y": 2, "color": [255, 128, 1], "strength": 50.5}]})");
    ASSERT_EQ(lights.size(), 1u);
    EXPECT_EQ(lights[0].position, (PixelLocation{8, 2}));
    EXPECT_EQ(lights[0].color, (Color{255, 128, 1}));
    EXPECT_EQ(lights[0].strength, 50.5);
}

TEST(LightsJson, KeepsOrderAndAcceptsAnyKeyOrder) {
    const auto lights = parse(R"({"lights": [
        {"x": 0, "y": 1, "color": [1, 2, 3], "strength": 1},
        {"strength": 2e6, "color": "#ABcdEF", "y": 0, "x": 1}]})");
    ASSERT_EQ(lights.size(), 2u);
    EXPECT_EQ(lights[0].position, (PixelLocation{0, 1}));
    EXPECT_EQ(lights[1].position, (PixelLocation{1, 0}));
    EXPECT_EQ(lights[1].color, (Color{0xAB, 0xCD, 0xEF}));  // 171, 205, 239
    EXPECT_EQ(lights[1].strength, 2e6);
}

TEST(LightsJson, EmptyListIsValid) { EXPECT_TRUE(parse(R"({"lights": []})").empty()); }

TEST(LightsJson, NumericEdgesThatAreAllowed) {
    // An integer strength is a number; the smallest positive double is > 0; 2^30 is
    // the largest coordinate the parser takes (the scene bounds it further).
    EXPECT_EQ(parse(with_field("strength", "7"))[0].strength, 7.0);
    EXPECT_EQ(parse(with_field("strength", "5e-324"))[0].strength, std::numeric_limits<double>::denorm_min());
    EXPECT_EQ(parse(with_field("strength", "1.7976931348623157e308"))[0].strength,
              std::numeric_limits<double>::max());
    EXPECT_EQ(parse(with_field("x", "1073741824"))[0].position.x, 1 << 30);
    EXPECT_EQ(parse(with_field("color", "[0, 255, 0]"))[0].color, (Color{0, 255, 0}));
    EXPECT_EQ(parse(with_field("color", "\"#000000\""))[0].color, (Color{0, 0, 0}));
}

TEST(LightsJson, ADuplicateKeyCountsOnceWithItsLastValue) {
    const auto lights = parse(R"({"lights": [{"x": 1, "x": 5, "y": 0, "color": [0, 0, 0], "strength": 1}]})");
    EXPECT_EQ(lights.at(0).position.x, 5);
}

// ---- Missing fields and unknown keys -------------------------------------------------------

TEST(LightsJson, EveryFieldIsRequired) {
    EXPECT_EQ(refusal(R"({"lights": [{"y": 4, "color": [1, 2, 3], "strength": 5}]})"),
              "l.json: light 0: \"x\" is missing");
    EXPECT_EQ(refusal(R"({"lights": [{"x": 3, "color": [1, 2, 3], "strength": 5}]})"),
              "l.json: light 0: \"y\" is missing");
    EXPECT_EQ(refusal(R"({"lights": [{"x": 3, "y": 4, "strength": 5}]})"), "l.json: light 0: \"color\" is missing");
    // The index counts from 0: the second light is light 1.
    EXPECT_EQ(refusal(R"({"lights": [{"x": 3, "y": 4, "color": [1, 2, 3], "strength": 5},
                                     {"x": 3, "y": 4, "color": [1, 2, 3]}]})"),
              "l.json: light 1: \"strength\" is missing");
    EXPECT_EQ(refusal(R"({"lights": [{}]})"), "l.json: light 0: \"x\" is missing");
}

TEST(LightsJson, UnknownKeysAreRefused) {
    EXPECT_EQ(refusal(R"({"lights": [{"x": 3, "y": 4, "color": [1, 2, 3], "strenght": 5}]})"),
              "l.json: light 0: unknown key \"strenght\" (expected x, y, color, strength, radius)");
    EXPECT_EQ(refusal(R"({"lights": [{"x": 3, "y": 4, "colour": [1, 2, 3], "strength": 5}]})"),
              "l.json: light 0: unknown key \"colour\" (expected x, y, color, strength, radius)");
    EXPECT_EQ(refusal(R"({"lights": [], "version": 2})"), "l.json: unknown key \"version\" (expected \"lights\")");
    EXPECT_EQ(refusal(R"({"Lights": []})"), "l.json: unknown key \"Lights\" (expected \"lights\")");
}

// ---- Coordinates ------------------------------------------------------------------------

TEST(LightsJson, CoordinatesMustBeNonNegativeIntegers) {
    const std::pair<const char*, const char*> cases[] = {
        {"1.5", "must be an integer pixel index, got 1.5"},
        {"3.0", "must be an integer pixel index, got 3.0"},
        {"1e2", "must be an integer pixel index, got 100.0"},
        {"\"3\"", "must be an integer pixel index, got \"3\""},
        {"true", "must be an integer pixel index, got true"},
        {"null", "must be an integer pixel index, got null"},
        {"[3]", "must be an integer pixel index, got an array of 1 element(s)"},
        {"-1", "must be a pixel index >= 0, got -1"},
        {"-9223372036854775808", "must be a pixel index >= 0, got -9223372036854775808"},
        {"1073741825", "must be a pixel index >= 0, got 1073741825"},  // 2^30 + 1: cannot be in any scene
        {"18446744073709551615", "must be a pixel index >= 0, got 18446744073709551615"},  // 2^64 - 1
        // Beyond 2^64 the JSON reader keeps the number as a double.
        {"100000000000000000000", "must be an integer pixel index, got 1e+20"},  // 10^20
    };
    for (const char* field : {"x", "y"}) {
        for (auto [value, message] : cases) {
            SCOPED_TRACE(std::string(field) + " = " + value);
            EXPECT_EQ(refusal(with_field(field, value)),
                      std::string("l.json: light 0: \"") + field + "\" " + message);
        }
    }
}

// ---- Strength ---------------------------------------------------------------------------

TEST(LightsJson, StrengthMustBeAFinitePositiveNumber) {
    const std::pair<const char*, const char*> cases[] = {
        {"0", "must be finite and > 0, got 0"},
        {"-0.0", "must be finite and > 0, got -0.0"},
        {"-5", "must be finite and > 0, got -5"},
        {"\"50\"", "must be a number, got \"50\""},
        {"null", "must be a number, got null"},
        {"false", "must be a number, got false"},
        {"{}", "must be a number, got an object with 0 key(s)"},
    };
    for (auto [value, message] : cases) {
        SCOPED_TRACE(value);
        EXPECT_EQ(refusal(with_field("strength", value)), std::string("l.json: light 0: \"strength\" ") + message);
    }
}

TEST(LightsJson, NumbersBeyondDoubleAreNotValidJson) {
    // 1e400 overflows a double; the reader refuses it (it cannot become inf).
    const std::string msg = refusal(with_field("strength", "1e400"));
    EXPECT_TRUE(starts_with(msg, "l.json: not valid JSON: ")) << msg;
    EXPECT_NE(msg.find("1e400"), std::string::npos) << msg;
}

// ---- Colour -----------------------------------------------------------------------------

TEST(LightsJson, ColourMustBeThreeBytesOrHex) {
    const std::pair<const char*, const char*> cases[] = {
        {"[256, 0, 0]", "\"color\" channel 0 must be an integer 0-255, got 256"},
        {"[0, -1, 0]", "\"color\" channel 1 must be an integer 0-255, got -1"},
        {"[0, 0, 1.5]", "\"color\" channel 2 must be an integer 0-255, got 1.5"},
        {"[0, 0, 255.0]", "\"color\" channel 2 must be an integer 0-255, got 255.0"},
        {"[0, \"1\", 0]", "\"color\" channel 1 must be an integer 0-255, got \"1\""},
        {"[18446744073709551615, 0, 0]", "\"color\" channel 0 must be an integer 0-255, got 18446744073709551615"},
        {"[[1], 2, 3]", "\"color\" channel 0 must be an integer 0-255, got an array of 1 element(s)"},
        {"[1, 2]", "\"color\" must be [r, g, b] or \"#rrggbb\", got an array of 2 element(s)"},
        {"[1, 2, 3, 4]", "\"color\" must be [r, g, b] or \"#rrggbb\", got an array of 4 element(s)"},
        {"7", "\"color\" must be [r, g, b] or \"#rrggbb\", got 7"},
        {"null", "\"color\" must be [r, g, b] or \"#rrggbb\", got null"},
        {"{\"r\": 1}", "\"color\" must be [r, g, b] or \"#rrggbb\", got an object with 1 key(s)"},
        {"\"#12345\"", "\"color\" must be \"#rrggbb\" or [r, g, b], got \"#12345\""},
        {"\"#1234567\"", "\"color\" must be \"#rrggbb\" or [r, g, b], got \"#1234567\""},
        {"\"#gg0000\"", "\"color\" must be \"#rrggbb\" or [r, g, b], got \"#gg0000\""},
        {"\"red\"", "\"color\" must be \"#rrggbb\" or [r, g, b], got \"red\""},
        {"\"ff0000\"", "\"color\" must be \"#rrggbb\" or [r, g, b], got \"ff0000\""},
    };
    for (auto [value, message] : cases) {
        SCOPED_TRACE(value);
        EXPECT_EQ(refusal(with_field("color", value)), std::string("l.json: light 0: ") + message);
    }
}

TEST(ParseHexColor, AcceptsBothCasesAndRefusesTheRest) {
    EXPECT_EQ(parse_hex_color("#ff8000"), (Color{255, 128, 0}));
    EXPECT_EQ(parse_hex_color("#FF8000"), (Color{255, 128, 0}));
    EXPECT_EQ(parse_hex_color("#0a0B0c"), (Color{10, 11, 12}));
    for (const char* bad : {"", "#", "#ff800", "#ff80001", "ff8000", " #ff8000", "#ff 800", "#-12345"}) {
        SCOPED_TRACE(bad);
        EXPECT_THROW(parse_hex_color(bad), std::invalid_argument);
    }
}

// ---- Document shape ------------------------------------------------------------------------

TEST(LightsJson, RootMustBeAnObjectWithALightsArray) {
    EXPECT_EQ(refusal("[]"), "l.json: expected an object {\"lights\": [...]}, got an array of 0 element(s)");
    EXPECT_EQ(refusal("42"), "l.json: expected an object {\"lights\": [...]}, got 42");
    EXPECT_EQ(refusal("\"lights\""), "l.json: expected an object {\"lights\": [...]}, got \"lights\"");
    EXPECT_EQ(refusal("null"), "l.json: expected an object {\"lights\": [...]}, got null");
    EXPECT_EQ(refusal("{}"), "l.json: the \"lights\" array is missing");
    EXPECT_EQ(refusal(R"({"lights": {}})"), "l.json: \"lights\" must be an array, got an object with 0 key(s)");
    EXPECT_EQ(refusal(R"({"lights": 3})"), "l.json: \"lights\" must be an array, got 3");
    EXPECT_EQ(refusal(R"({"lights": [3]})"), "l.json: light 0 must be an object, got 3");
    EXPECT_EQ(refusal(R"({"lights": [{"x": 0, "y": 0, "color": [0, 0, 0], "strength": 1}, [1, 2]]})"),
              "l.json: light 1 must be an object, got an array of 2 element(s)");
}

TEST(LightsJson, SyntaxErrorsAreNotValidJson) {
    for (const char* text : {"", " ", "{", R"({"lights": [)", R"({"lights": []} trailing)", R"({"lights": [],})",
                             "{\"lights\": [] /* comment */}", "{'lights': []}", "\xff\xfe{}", "{\"\xc3\x28\": 1}"}) {
        SCOPED_TRACE(text);
        EXPECT_TRUE(starts_with(refusal(text), "l.json: not valid JSON: ")) << refusal(text);
    }
}

// ---- Hostile values: messages stay short, nothing overflows ----------------------------------

TEST(LightsJson, LongValuesAreCutInMessages) {
    const std::string long_text(5000, 'a');
    const std::string msg = refusal(with_field("strength", "\"" + long_text + "\""));
    // The quote is the JSON text cut at 40 characters: '"' and 39 'a's, then "...".
    EXPECT_EQ(msg, "l.json: light 0: \"strength\" must be a number, got \"" + std::string(39, 'a') + "...");
    const std::string key_msg =
        refusal(R"({"lights": [{")" + long_text + R"(": 1, "x": 3, "y": 4, "color": [1, 2, 3], "strength": 5}]})");
    EXPECT_EQ(key_msg, "l.json: light 0: unknown key \"" + std::string(40, 'a') +
                           "...\" (expected x, y, color, strength, radius)");
}

TEST(LightsJson, DeepNestingIsRefusedWithoutExhaustingTheStack) {
    // 100 000 nested arrays where a light should be: the message describes the
    // outer array by its size, without walking into it.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    EXPECT_EQ(refusal(R"({"lights": [)" + deep + "]}"), "l.json: light 0 must be an object, got an array of 1 element(s)");
    EXPECT_EQ(refusal(with_field("color", deep)),
              "l.json: light 0: \"color\" must be [r, g, b] or \"#rrggbb\", got an array of 1 element(s)");
}

// ---- Against the scene ----------------------------------------------------------------------

TEST(ValidateLights, BoundsAreHalfOpen) {
    const Image scene(5, 3);
    Light corner;
    corner.position = {4, 2};  // the last pixel: inside
    EXPECT_NO_THROW(validate_lights({corner}, scene));
    Light right;
    right.position = {5, 0};
    Light below;
    below.position = {0, 3};
    Light left;
    left.position = {-1, 0};
    auto message = [&](const std::vector<Light>& lights, const std::string& source) {
        try {
            validate_lights(lights, scene, source);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(message({corner, right}, "l.json"), "l.json: light 1: x = 5 is outside the image (0 <= x < 5)");
    EXPECT_EQ(message({below}, "l.json"), "l.json: light 0: y = 3 is outside the image (0 <= y < 3)");
    EXPECT_EQ(message({left}, ""), "light 0: x = -1 is outside the image (0 <= x < 5)");
}

TEST(ValidateLights, StrengthMustBeFiniteAndPositive) {
    const Image scene(2, 2);
    for (double s : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
        Light l;
        l.strength = s;
        SCOPED_TRACE(s);
        EXPECT_THROW(validate_lights({l}, scene), std::invalid_argument);
    }
}

// ---- Files --------------------------------------------------------------------------------

TEST(LoadLightsFile, ReadsAndNamesTheFileInMessages) {
    TempDir dir;
    const std::string path = dir / "lights.json";
    std::ofstream(path) << R"({"lights": [{"x": 1, "y": 2, "color": "#010203", "strength": 3}]})";
    const auto lights = load_lights_file(path);
    ASSERT_EQ(lights.size(), 1u);
    EXPECT_EQ(lights[0].color, (Color{1, 2, 3}));
    std::ofstream(path) << R"({"lights": [{"x": 1, "y": 2, "color": "#010203"}]})";
    EXPECT_EQ(invalid_argument_message([&] { load_lights_file(path); }), path + ": light 0: \"strength\" is missing");
}

TEST(LoadLightsFile, MissingDirectoryFifoAndOversizedFiles) {
    TempDir dir;
    const std::string missing = dir / "missing.json";
    EXPECT_EQ(invalid_argument_message([&] { load_lights_file(missing); }), missing + ": no such file");
    const std::string folder = dir / "folder";
    fs::create_directory(folder);
    EXPECT_EQ(invalid_argument_message([&] { load_lights_file(folder); }),
              folder + ": is a directory, not a lights file");
    const std::string fifo = dir / "fifo.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(invalid_argument_message([&] { load_lights_file(fifo); }),
              fifo + ": is not a regular file (a lights file was expected)");
    // One byte above the 64 MiB limit (a sparse file: nothing is written).
    const std::string big = dir / "big.json";
    std::ofstream(big).close();
    fs::resize_file(big, (1u << 26) + 1);
    EXPECT_EQ(invalid_argument_message([&] { load_lights_file(big); }),
              big + ": lights file is 67108865 bytes, above the limit of 67108864");
    const std::string empty = dir / "empty.json";
    std::ofstream(empty).close();
    EXPECT_TRUE(starts_with(invalid_argument_message([&] { load_lights_file(empty); }), empty + ": not valid JSON: "));
}

// Every file of the fuzzer's seed corpus (tests/fuzz/corpus_lights/, where crash
// reproducers are kept too) parses or is refused with std::invalid_argument.
TEST(LightsJsonCorpus, SeedsParseOrAreRefusedCleanly) {
    const fs::path dir = fs::path(RAYCASTER_SOURCE_DIR) / "tests" / "fuzz" / "corpus_lights";
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    int files = 0, parsed = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        ++files;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        try {
            parse_lights_json(text, entry.path().filename().string());
            ++parsed;
        } catch (const std::invalid_argument&) {
        }
    }
    EXPECT_GE(files, 5);
    EXPECT_GE(parsed, 1);
}

}  // namespace
}  // namespace raycaster
