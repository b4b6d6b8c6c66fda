// The number parsers both command lines share (src/apps/numbers.hpp). Expected
// values are the decimal reading of each text, worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "apps/numbers.hpp"

namespace raycaster::apps {
namespace {

constexpr std::uint64_t kAll = std::numeric_limits<std::uint64_t>::max();

TEST(ParseDecimal, DigitsWithAnOptionalPlus) {
    EXPECT_EQ(parse_decimal("0", kAll), 0u);
    EXPECT_EQ(parse_decimal("+7", kAll), 7u);
    EXPECT_EQ(parse_decimal("010", kAll), 10u);  // decimal, never octal
    EXPECT_EQ(parse_decimal("18446744073709551615", kAll), kAll);
    for (const char* bad : {"", "+", "-1", " 1", "1 ", "1.0", "1e3", "0x10", "++1", "1,2", "one"}) {
        EXPECT_FALSE(parse_decimal(bad, kAll).has_value()) << "'" << bad << "'";
    }
}

TEST(ParseDecimal, AboveTheMaximumRefusedOrCapped) {
    EXPECT_EQ(parse_decimal("1024", 1024), 1024u);
    EXPECT_FALSE(parse_decimal("1025", 1024).has_value());
    EXPECT_EQ(parse_decimal("1025", 1024, Above::cap), 1024u);
    // 2^64 and 10^30 do not fit 64 bits: refused, or the cap.
    EXPECT_FALSE(parse_decimal("18446744073709551616", kAll).has_value());
    EXPECT_EQ(parse_decimal("1000000000000000000000000000000", 1024, Above::cap), 1024u);
    // Still no number when a non-digit follows the overflow.
    EXPECT_FALSE(parse_decimal("1000000000000000000000000000000x", 1024, Above::cap).has_value());
}

TEST(ParseReal, WholeStringInTheCLocale) {
    EXPECT_EQ(parse_real("0.5"), 0.5);
    EXPECT_EQ(parse_real("+1e5"), 100000.0);
    EXPECT_EQ(parse_real("-2.25"), -2.25);
    EXPECT_TRUE(std::isinf(*parse_real("inf")));
    EXPECT_TRUE(std::isnan(*parse_real("nan")));
    for (const char* bad : {"", "+", " 1", "1 ", "0.1x", "1,5", "+-1", "1e400", "abc"}) {
        EXPECT_FALSE(parse_real(bad).has_value()) << "'" << bad << "'";
    }
}

TEST(Validators, RewriteTheItemCanonically) {
    std::string item = "+010";
    EXPECT_EQ(integer_in(1, 100)(item), "");
    EXPECT_EQ(item, "10");
    item = "101";
    EXPECT_EQ(integer_in(1, 100)(item), "'101' is not an integer in [1, 100]");
    item = "0.1";
    EXPECT_EQ(finite_real("> 0", [](double v) { return v > 0; })(item), "");
    EXPECT_EQ(item, "0.10000000000000001");  // %.17g: the double nearest 0.1, exactly
    item = "inf";
    EXPECT_EQ(finite_real("> 0", [](double v) { return v > 0; })(item), "'inf' is not a finite number > 0");
    enum class Pick { left = 3, right = 9 };
    item = "right";
    EXPECT_EQ(one_of<Pick>({{"left", Pick::left}, {"right", Pick::right}})(item), "");
    EXPECT_EQ(item, "9");
    item = "3";
    EXPECT_EQ(one_of<Pick>({{"left", Pick::left}, {"right", Pick::right}})(item), "'3' is not one of left,right");
}

}  // namespace
}  // namespace raycaster::apps
