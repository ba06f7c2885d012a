// KeyTable: the one mechanism every configuration section declares its keys with.
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/key_table.hpp"

namespace swicp {
namespace {

enum class Mode { off, on };

struct Settings {
  double size = 1.0;
  int count = 5;
  std::size_t limit = 3;
  std::optional<double> chosen;
  bool enabled = true;
  Mode mode = Mode::on;
};

const KeyTable<Settings>& table() {
  using key_table::Relation;
  static const KeyTable<Settings> t = [] {
    KeyTable<Settings> k("demo");
    k.number("size", &Settings::size, 0.0, 10.0, "a size (m)", /*low_open=*/true);
    k.number("count", &Settings::count, 1, 100, "a count");
    k.number("limit", &Settings::limit, 1, 100, "at most count").relation(Relation::at_most, "count");
    k.automatic("chosen", &Settings::chosen, 0.5, 20.0, "auto or a number").relation(Relation::at_least, "size", 2.0);
    k.flag("enabled", &Settings::enabled, "a switch");
    k.choice("mode", &Settings::mode, {{"off", Mode::off}, {"on", Mode::on}}, "a mode");
    return k;
  }();
  return t;
}

std::string errorOf(const std::string& text) {
  Settings s;
  try {
    table().parse(IniDocument::parse(text, "t.ini"), s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(KeyTable, ParsesEveryTypeAndKeepsAbsentKeys) {
  Settings s;
  table().parse(IniDocument::parse("[demo]\nsize = 2.5\nlimit = 4\nchosen = 6\nenabled = false\nmode = off\n", "t.ini"),
                s);
  EXPECT_DOUBLE_EQ(s.size, 2.5);
  EXPECT_EQ(s.count, 5);  // absent: the default stays
  EXPECT_EQ(s.limit, 4U);
  ASSERT_TRUE(s.chosen.has_value());
  EXPECT_DOUBLE_EQ(*s.chosen, 6.0);
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.mode, Mode::off);
  table().parse(IniDocument::parse("[demo]\nchosen = auto\n", "t.ini"), s);
  EXPECT_FALSE(s.chosen.has_value());
}

TEST(KeyTable, ErrorsNameFileLineKeyAndBound) {
  EXPECT_EQ(errorOf("[demo]\n\nsize = 0\n"), "t.ini:3: demo.size = 0 is out of range (0, 10]");
  EXPECT_EQ(errorOf("[demo]\ncount = 2.5\n").rfind("t.ini:2: demo.count", 0), 0U);
  EXPECT_EQ(errorOf("[demo]\nsise = 1\n"), "t.ini:2: demo.sise: unknown key 'sise' (did you mean 'size'?)");
  EXPECT_EQ(errorOf("[demo]\nmode = maybe\n"), "t.ini:2: demo.mode = 'maybe' must be off or on");
  EXPECT_NE(errorOf("[demo]\nenabled = 2\n").find("t.ini:2: demo.enabled"), std::string::npos);
}

TEST(KeyTable, RelationsAreCheckedAfterEveryKeyIsReadAtTheKeysLine) {
  // limit <= count: both given, limit's line; count alone given, count's line.
  EXPECT_EQ(errorOf("[demo]\nlimit = 9\ncount = 8\n"), "t.ini:2: demo.limit = 9 must be <= count = 8");
  EXPECT_EQ(errorOf("[demo]\n\ncount = 2\n"), "t.ini:3: demo.limit = 3 must be <= count = 2");
  EXPECT_EQ(errorOf("[demo]\nchosen = 1\nsize = 1\n"), "t.ini:2: demo.chosen = 1 must be >= 2 * size = 2");
  EXPECT_EQ(errorOf("[demo]\nchosen = auto\nsize = 5\n"), "");  // auto: nothing to compare
}

TEST(KeyTable, OverridesAreNamedAsSuch) {
  auto doc = IniDocument::parse("[demo]\n", "t.ini");
  doc.set("demo", "size", "-1");
  Settings s;
  try {
    table().parse(doc, s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "t.ini (override): demo.size = -1 is out of range (0, 10]");
  }
}

TEST(KeyTable, ValidateChecksSettingsBuiltInCode) {
  Settings s;
  EXPECT_NO_THROW(table().validate(s));
  s.limit = 6;
  EXPECT_THROW(table().validate(s), Error);
  s = {};
  s.size = std::numeric_limits<double>::quiet_NaN();  // NaN means "auto" only for auto keys
  EXPECT_THROW(table().validate(s), Error);
  s = {};
  s.size = 11.0;
  try {
    table().validate(s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "demo.size = 11 is out of range (0, 10]");
  }
}

TEST(KeyTable, KeysDocumentDefaultsAndRangesInThePluginGrammar) {
  const auto keys = table().keys();
  ASSERT_EQ(keys.size(), 6U);
  EXPECT_EQ(keys[0].markdownRow(), "| `demo.size` | `1` | (0, 10] | a size (m) |");
  EXPECT_EQ(keys[2].range, "[1, 100], <= count");
  EXPECT_EQ(keys[3].default_value, "auto");
  EXPECT_EQ(keys[3].markdownRow(), "| `demo.chosen` | `auto` | auto \\| [0.5, 20], >= 2 * size | auto or a number |");
  EXPECT_EQ(keys[4].range, "true|false");
  EXPECT_EQ(keys[5].range, "off|on");
  EXPECT_EQ(keys[5].default_value, "on");
}

TEST(KeyTable, ADeclarationMistakeIsCaughtWhenTheTableIsBuilt) {
  KeyTable<Settings> k("demo");
  EXPECT_THROW(k.relation(key_table::Relation::at_most, "size"), Error);  // nothing to attach it to
  k.number("size", &Settings::size, 0.0, 1.0, "x");
  EXPECT_THROW(k.number("size", &Settings::size, 0.0, 1.0, "again"), Error);
  k.flag("enabled", &Settings::enabled, "a switch");
  EXPECT_THROW(k.relation(key_table::Relation::at_most, "size"), Error);  // a flag has no number to compare
}

}  // namespace
}  // namespace swicp
