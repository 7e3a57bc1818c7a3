// Tests of drivers/formats/CommandLine: a small program's options read through cli::Parser, each
// mistake in the program's own words and the first one on the line reported; the value checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "drivers/formats/CommandLine.hpp"

namespace explorb::formats::cli {
namespace {

// A program: [--help] [--json] [--name TEXT] [--rate R (0..10)] [--range FROM TO] [FILE].
struct Program {
  bool help{false}, json{false};
  std::string name, file;
  double rate{1}, from{0}, to{0};
  int rateReads{0};

  std::string parse(const std::vector<std::string>& args) {
    Parser p;
    p.stopFlag("-h,--help", help);
    p.flag("--json", json);
    p.text("--name", name, "--name needs a TEXT");
    p.option("--rate", 1, "--rate needs a value", [this](const Values& v) {
      const std::optional<double> r = number(v[0], 0, 10);
      ++rateReads;
      if (r) rate = *r;
      return r ? "" : "--rate: expected 0..10, got \"" + v[0] + "\"";
    });
    p.option("--range", 2, "--range needs FROM TO", [this](const Values& v) {
      const auto a = number(v[0]), b = number(v[1]);
      if (!a || !b || *b <= *a) return std::string("--range expects FROM < TO");
      from = *a;
      to = *b;
      return std::string();
    });
    return p.parse(args, [this](const std::string& a) {
      if (!a.empty() && a[0] == '-') return "unknown option '" + a + "'";
      if (!file.empty()) return "one FILE only, got '" + file + "' and '" + a + "'";
      file = a;
      return std::string();
    });
  }
};

std::string errorOf(const std::vector<std::string>& args) { return Program{}.parse(args); }

TEST(FormatsCommandLine, ReadsWhatItDeclares) {
  Program p;
  ASSERT_EQ(p.parse({"in.g2o", "--json", "--rate", "2.5", "--name", "x", "--range", "-1", "3"}), "");
  EXPECT_TRUE(p.json);
  EXPECT_FALSE(p.help);
  EXPECT_EQ(p.file, "in.g2o");
  EXPECT_EQ(p.name, "x");
  EXPECT_EQ(p.rate, 2.5);
  EXPECT_EQ(p.from, -1);
  EXPECT_EQ(p.to, 3);
  Program q;
  ASSERT_EQ(q.parse({}), "");
  EXPECT_EQ(q.rate, 1) << "an option not given keeps the program's default";
}

TEST(FormatsCommandLine, EachMistakeInTheProgramsWords) {
  EXPECT_EQ(errorOf({"--bogus"}), "unknown option '--bogus'");
  EXPECT_EQ(errorOf({"-x"}), "unknown option '-x'");
  EXPECT_EQ(errorOf({"a", "b"}), "one FILE only, got 'a' and 'b'");
  EXPECT_EQ(errorOf({"--name"}), "--name needs a TEXT");
  EXPECT_EQ(errorOf({"--rate"}), "--rate needs a value");
  EXPECT_EQ(errorOf({"--range", "1"}), "--range needs FROM TO");
  EXPECT_EQ(errorOf({"--rate", "11"}), "--rate: expected 0..10, got \"11\"");
  EXPECT_EQ(errorOf({"--rate", "-0.5"}), "--rate: expected 0..10, got \"-0.5\"");
  EXPECT_EQ(errorOf({"--rate", "nan"}), "--rate: expected 0..10, got \"nan\"");
  EXPECT_EQ(errorOf({"--rate", "inf"}), "--rate: expected 0..10, got \"inf\"");
  EXPECT_EQ(errorOf({"--rate", "2x"}), "--rate: expected 0..10, got \"2x\"");
  EXPECT_EQ(errorOf({"--rate", ""}), "--rate: expected 0..10, got \"\"");
  EXPECT_EQ(errorOf({"--range", "2", "1"}), "--range expects FROM < TO");
  EXPECT_EQ(errorOf({"--json=yes"}), "unknown option '--json=yes'") << "a flag takes no value";
  EXPECT_EQ(errorOf({"--"}), "unknown option '--'");
  EXPECT_EQ(errorOf({"-hx"}), "unknown option '-hx'") << "short flags are not grouped";
  EXPECT_EQ(errorOf({"--help=1"}), "unknown option '--help=1'");
}

TEST(FormatsCommandLine, TheFirstMistakeOnTheLineIsReported) {
  EXPECT_EQ(errorOf({"--bogus", "--rate", "11"}), "unknown option '--bogus'");
  EXPECT_EQ(errorOf({"--rate", "11", "--bogus"}), "--rate: expected 0..10, got \"11\"");
  EXPECT_EQ(errorOf({"a", "b", "--rate"}), "one FILE only, got 'a' and 'b'");
  EXPECT_EQ(errorOf({"--range", "2", "1", "--name"}), "--range expects FROM < TO");
  EXPECT_EQ(errorOf({"--bogus", "--json=1"}), "unknown option '--bogus'");
}

TEST(FormatsCommandLine, ValuesAreTheNextArgumentsWhateverTheyLookLike) {
  Program p;
  ASSERT_EQ(p.parse({"--name", "--json", "--range", "-2", "-1"}), "");
  EXPECT_EQ(p.name, "--json");
  EXPECT_FALSE(p.json);
  EXPECT_EQ(p.from, -2);
  Program q;
  ASSERT_EQ(q.parse({"--name", ""}), "");
  EXPECT_EQ(q.name, "");
  Program r;
  ASSERT_EQ(r.parse({"--name=a", "--rate=3"}), "");
  EXPECT_EQ(r.name, "a");
  EXPECT_EQ(r.rate, 3);
}

TEST(FormatsCommandLine, ARepeatedOptionIsReadEachTimeTheLastWins) {
  Program p;
  ASSERT_EQ(p.parse({"--rate", "2", "--rate", "3", "--json", "--json"}), "");
  EXPECT_EQ(p.rate, 3);
  EXPECT_EQ(p.rateReads, 2);
  EXPECT_EQ(errorOf({"--rate", "2", "--rate", "12"}), "--rate: expected 0..10, got \"12\"");
}

TEST(FormatsCommandLine, AStopFlagEndsTheReading) {
  Program p;
  ASSERT_EQ(p.parse({"f", "--help", "--bogus", "--rate", "11"}), "");
  EXPECT_TRUE(p.help);
  EXPECT_EQ(p.file, "f");
  Program q;
  ASSERT_EQ(q.parse({"-h", "--rate", "11"}), "");
  EXPECT_TRUE(q.help);
  EXPECT_EQ(errorOf({"--bogus", "--help"}), "unknown option '--bogus'") << "a mistake before it still counts";
  EXPECT_EQ(errorOf({"--rate", "11", "--help"}), "--rate: expected 0..10, got \"11\"");
}

TEST(FormatsCommandLine, ValueChecks) {
  EXPECT_EQ(number("2.5", 0, 10), 2.5);
  EXPECT_EQ(number(" 1e1", 0, 10), 10) << "strtod's syntax";
  EXPECT_EQ(number("10.5", 0, 10), std::nullopt);
  EXPECT_EQ(number("nan"), std::nullopt);
  EXPECT_EQ(number("inf"), std::nullopt) << "finite without bounds";
  EXPECT_EQ(number("inf", 0, std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
  EXPECT_EQ(number(""), std::nullopt);
  EXPECT_EQ(number("1 "), std::nullopt);
  EXPECT_EQ(wholeNumber("1e3", 0, 4294967295.0), 1000);
  EXPECT_EQ(wholeNumber("1.5", 0, 10), std::nullopt);
  EXPECT_EQ(wholeNumber("4294967296", 0, 4294967295.0), std::nullopt);
  EXPECT_EQ(integer(" +7", 0, 10), 7) << "strtoll's syntax";
  EXPECT_EQ(integer("-3", -5, 5), -3);
  EXPECT_EQ(integer("1e1", 0, 100), std::nullopt);
  EXPECT_EQ(integer("0x10", 0, 100), std::nullopt) << "base 10";
  EXPECT_EQ(integer("11", 0, 10), std::nullopt);
  EXPECT_EQ(unsignedInteger("42", 0, 100), 42u);
  EXPECT_EQ(unsignedInteger("4294967296", 0, 0xFFFFFFFF), std::nullopt);
  EXPECT_EQ(unsignedInteger("+1", 0, 100), std::nullopt) << "digits only";
  EXPECT_EQ(unsignedInteger("-1", 0, 100), std::nullopt);
  EXPECT_EQ(unsignedInteger("1e2", 0, 1000), std::nullopt);
  EXPECT_EQ(unsignedInteger("", 0, 100), std::nullopt);
  EXPECT_EQ(unsignedInteger("1", 2, 100), std::nullopt);
  EXPECT_EQ(oneOf("off", {"on", "off"}), 1u);
  EXPECT_EQ(oneOf("Off", {"on", "off"}), std::nullopt);
}

}  // namespace
}  // namespace explorb::formats::cli
