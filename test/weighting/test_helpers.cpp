// plugin_helpers.hpp: the range grammar and parameter validation every plugin relies on.
#include <gtest/gtest.h>

#include "swicp/weighting/plugin_helpers.hpp"

namespace swicp::plugin {
namespace {

TEST(PluginRange, IntervalsRespectOpenAndClosedEnds) {
  const auto range = detail::Range::parse("(0, 1]");
  EXPECT_FALSE(range.accepts("0"));
  EXPECT_TRUE(range.accepts("1e-9"));
  EXPECT_TRUE(range.accepts("1"));
  EXPECT_FALSE(range.accepts("1.0001"));
  EXPECT_FALSE(range.accepts("nan"));
  EXPECT_FALSE(range.accepts("0.5x"));
  EXPECT_TRUE(detail::Range::parse("[0, inf)").accepts("1e30"));
  EXPECT_FALSE(detail::Range::parse("[0, inf)").accepts("inf"));
}

TEST(PluginRange, IntegersWordsAndMixtures) {
  const auto integer = detail::Range::parse("integer [1, 10]");
  EXPECT_TRUE(integer.accepts("3"));
  EXPECT_FALSE(integer.accepts("3.5"));
  EXPECT_FALSE(integer.accepts("11"));
  const auto mixed = detail::Range::parse("auto|(0, 5)");
  EXPECT_TRUE(mixed.accepts("auto"));
  EXPECT_TRUE(mixed.accepts("2"));
  EXPECT_FALSE(mixed.accepts("Auto"));
  EXPECT_FALSE(mixed.accepts("5"));
  EXPECT_TRUE(detail::Range::parse("any: names").accepts("whatever, you like"));
}

constexpr std::array<swicp_param_doc, 2> kDocs = {{
    {"scale", "0.5", "(0, 10]", "a scale"},
    {"class.<name>", "", "[0, 1]", "per class"},
}};

Params makeParams(const std::vector<swicp_param>& values) {
  swicp_create_args args{};
  args.struct_size = sizeof(args);
  args.stage_name = "s";
  args.params = values.data();
  args.param_count = values.size();
  return Params(args, kDocs.data(), kDocs.size());
}

TEST(PluginParams, DefaultsFamiliesAndErrors) {
  EXPECT_DOUBLE_EQ(makeParams({}).real("scale"), 0.5);
  const Params params = makeParams({{"scale", " 2 "}, {"class.car", "0.1"}, {"class.road", "1"}});
  EXPECT_DOUBLE_EQ(params.real("scale"), 2.0);
  ASSERT_EQ(params.family("class.").size(), 2U);
  EXPECT_EQ(params.family("class.")[0].key, "car");
  try {
    makeParams({{"scael", "1"}});
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(),
                 "bad parameter: stage 's': unknown parameter 'scael' (did you mean 'scale'?); valid keys: "
                 "scale ((0, 10], default 0.5), class.<name> ([0, 1], default none)");
  }
  EXPECT_THROW(makeParams({{"class.", "1"}}), ParameterError);  // an empty family member is no key
  EXPECT_THROW(makeParams({{"class.car", "2"}}), ParameterError);
}

}  // namespace
}  // namespace swicp::plugin
