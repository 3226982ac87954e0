// The plugins' attributes: a bad one in the crane's MJCF fails the load naming it, and the
// attribute rules on the text alone (what plugins::Attributes applies to mj_getPluginConfig's value).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "plugins/attributes.h"
#include "sim/model.h"

namespace crane::sim {
namespace {

// Bad configuration fails the load with a message naming the attribute.
class BadConfig : public ::testing::Test {
 protected:
  static std::string Read(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  // Writes crane.xml with `from` replaced by `to` next to a copy of the
  // structure it includes, loads it, and returns the error.
  std::string LoadError(const std::string& from, const std::string& to) {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "bad_config";
    std::filesystem::create_directories(dir);
    const std::filesystem::path mjcf = std::filesystem::path(DefaultModelPath()).parent_path();
    std::filesystem::copy_file(mjcf / "crane_structure.xml", dir / "crane_structure.xml",
                               std::filesystem::copy_options::overwrite_existing);
    std::string xml = Read(DefaultModelPath());
    const auto at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    xml.replace(at, from.size(), to);
    const auto path = (dir / "crane.xml").string();
    std::ofstream(path) << xml;
    try {
      auto model = LoadModel(path);
      auto data = MakeData(model.get());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(BadConfig, EachKindOfBadAttributeIsNamed) {
  struct Case { std::string from, to, expect; };
  const Case cases[] = {
      {R"(<config key="bore" value="0.160"/>)", R"(<config key="bore" value="4.0abc"/>)",
       "'bore' = '4.0abc' is not a number"},
      {R"(<config key="bore" value="0.160"/>)",
       R"(<config key="bore" value="0.160"/><config key="colour" value="red"/>)", "colour"},
      {R"(<config key="bore" value="0.160"/>)", "", "missing required attribute 'bore'"},
      {R"(<config key="bore" value="0.160"/>)", R"(<config key="bore" value="-0.16"/>)",
       "'bore' = '-0.16' is outside (0, 2] m"},
      {R"(<config key="bore" value="0.160"/>)", R"(<config key="bore" value="0.09"/>)",
       "rod diameter 0.1 m must be smaller than the bore 0.09 m"},
      {R"(<config key="deadband_out" value="0.24"/>)", R"(<config key="deadband_out" value="1.2"/>)",
       "'deadband_out' = '1.2' is outside [0, 1)"},
      {R"(<config key="linkage" value="main"/>)", R"(<config key="linkage" value="mian"/>)",
       "linkage 'mian': the model has no joint named 'mian'"},
      {R"(<config key="linkage" value="main"/>)", R"(<config key="linkage" value="ma in"/>)",
       "'linkage' = 'ma in' is not a name"},
      {R"(<config key="rod" value="0.055 0.055 0.050 0.050"/>)", R"(<config key="rod" value="0.055 0.055 0.050"/>)",
       "'rod' = '0.055 0.055 0.050' needs 4 numbers, has 3"},
  };
  for (const auto& k : cases) {
    const std::string error = LoadError(k.from, k.to);
    EXPECT_NE(error.find(k.expect), std::string::npos) << "expected '" << k.expect << "' in: " << error;
  }
  const std::string actdim = LoadError(R"(instance="main" actdim="4")", R"(instance="main" actdim="3")");
  EXPECT_NE(actdim.find("needs actdim=\"4\" (has 3)"), std::string::npos) << actdim;
}

// The attribute rules on the text alone (what Attributes applies to
// mj_getPluginConfig's value; fuzz/attributes_fuzz.cc fuzzes them).
std::string AttributeError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AttributeText, NumbersListsIntegersAndChoices) {
  namespace a = plugins::attribute;
  const std::string w = "plugin 'p' instance 'i'";
  const plugins::Range any{-1e300, 1e300};
  EXPECT_FALSE(a::AttributeText(nullptr));
  EXPECT_FALSE(a::AttributeText(" \t "));
  EXPECT_EQ(*a::AttributeText(" 1 "), " 1 ");
  EXPECT_EQ(a::Number(w, "k", " +0.25 ", any, std::nullopt), 0.25);
  EXPECT_EQ(a::Number(w, "k", std::nullopt, any, 7.0), 7.0);
  EXPECT_EQ(AttributeError([&] { a::Number(w, "k", std::nullopt, plugins::Positive("m", 2), std::nullopt); }),
            "plugin 'p' instance 'i': missing required attribute 'k' (a number in (0, 2] m)");
  EXPECT_EQ(AttributeError([&] { a::Number(w, "k", "4.0abc", any, std::nullopt); }),
            "plugin 'p' instance 'i': attribute 'k' = '4.0abc' is not a number");
  EXPECT_EQ(AttributeError([&] { a::Number(w, "k", "-0.16", plugins::Positive("m", 2), std::nullopt); }),
            "plugin 'p' instance 'i': attribute 'k' = '-0.16' is outside (0, 2] m");
  EXPECT_NE(AttributeError([&] { a::Number(w, "k", "1e999", any, std::nullopt); }).find("is not a number"),
            std::string::npos);
  EXPECT_EQ(a::List(w, "k", " 1\t2\n 3 ", 3, any, std::nullopt), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(AttributeError([&] { a::List(w, "k", "1 2", 3, any, std::nullopt); }),
            "plugin 'p' instance 'i': attribute 'k' = '1 2' needs 3 numbers, has 2");
  EXPECT_EQ(a::Integer(w, "k", " -12 ", -100, 100, std::nullopt), -12);
  EXPECT_NE(AttributeError([&] { a::Integer(w, "k", "4.5", 0, 10, std::nullopt); }).find("is not an integer"),
            std::string::npos);
  EXPECT_NE(AttributeError([&] { a::Integer(w, "k", "11", 0, 10, std::nullopt); }).find("is outside [0, 10]"),
            std::string::npos);
  EXPECT_EQ(a::Choice(w, "k", " main ", {"main", "knuckle"}), "main");
  EXPECT_EQ(AttributeError([&] { a::Choice(w, "k", "mian", {"main", "knuckle"}); }),
            "plugin 'p' instance 'i': attribute 'k' = 'mian' is not one of 'main', 'knuckle'");
}

// Found by fuzz/attributes_fuzz.cc's check against strtod: "+-5" was read as
// -5 (the '+' dropped, then from_chars took "-5").
TEST(AttributeText, PlusMinusIsNotANumber) {
  namespace a = plugins::attribute;
  EXPECT_FALSE(plugins::ParseNumber("+-5"));
  EXPECT_FALSE(plugins::ParseNumber(" +-0.5e3"));
  EXPECT_EQ(plugins::ParseNumber("+5"), 5.0);
  EXPECT_EQ(plugins::ParseNumber("-5"), -5.0);
  EXPECT_NE(AttributeError([] { a::Number("w", "k", "+-5", {-10, 10}, std::nullopt); }).find("is not a number"),
            std::string::npos);
  EXPECT_NE(AttributeError([] {
              a::List("w", "k", "1 +-2", 2, {-10, 10}, std::nullopt);
            }).find("'+-2' is not a number"),
            std::string::npos);
}

}  // namespace
}  // namespace crane::sim
