// The strict config reader (core/config_io.h) with an enum type it does not know: the
// EnumNames hook (core/enum_names.h) gives the names it reads, writes and documents. The
// scenario language's own tests (tests/scenarios/config_io_test.cc) cover the rest.
#include "core/config_io.h"

#include <gtest/gtest.h>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lagr::core {
namespace {

enum class Fruit { kApple, kPear };

}  // namespace

template <>
struct EnumNames<Fruit> {
  static constexpr const char* kNoun = "fruit";
  static constexpr const char* kType = "fruit";
  static std::string_view Name(Fruit f) { return f == Fruit::kApple ? "apple" : "pear"; }
  static std::optional<Fruit> Parse(std::string_view s) {
    if (s == "apple") return Fruit::kApple;
    if (s == "pear") return Fruit::kPear;
    return std::nullopt;
  }
  static std::string AllNames() { return "apple, pear"; }
};

namespace {

struct Basket {
  Fruit first = Fruit::kPear;
  std::vector<Fruit> more;
  template <class V>
  void Visit(V& v) {
    v.Field("first", first, {"the first fruit"});
    v.Field("more", more, {"further fruit"});
  }
};

static_assert(NamedEnum<Fruit>);
static_assert(!NamedEnum<int>);

std::vector<std::string> Read(const std::string& yaml, Basket& b) {
  YamlReader r("basket.yaml");
  r.ReadRoot(YAML::Load(yaml), b);
  std::vector<std::string> out;
  for (const auto& d : r.diagnostics()) out.push_back(d.ToString());
  return out;
}

TEST(ConfigEnum, ReadsNamesThroughTheHook) {
  Basket b;
  EXPECT_TRUE(Read("first: apple\nmore: [pear, apple]\n", b).empty());
  EXPECT_EQ(b.first, Fruit::kApple);
  EXPECT_EQ(b.more, (std::vector<Fruit>{Fruit::kPear, Fruit::kApple}));
}

TEST(ConfigEnum, NamesTheKindAndTheChoicesOfABadValue) {
  Basket b;
  EXPECT_EQ(
      Read("first: plum\n", b),
      (std::vector<std::string>{
          "basket.yaml:1:8: error: first: unknown fruit 'plum' (expected one of: apple, pear)"}));
  EXPECT_EQ(b.first, Fruit::kPear);
  EXPECT_EQ(Read("first: [apple]\nmore: [apple, {a: 1}]\n", b),
            (std::vector<std::string>{
                "basket.yaml:1:8: error: first: expected a fruit name, got a list",
                "basket.yaml:2:15: error: more[1]: expected a fruit name, got a mapping"}));
}

TEST(ConfigEnum, WritesAndDocumentsTheName) {
  Basket b;
  b.more = {Fruit::kApple};
  EXPECT_EQ(ToYaml(b), "first: pear\nmore:\n  - apple");
  SchemaWriter w;
  const std::string doc = w.Document(b);
  EXPECT_NE(doc.find("| `first` | fruit | pear |  |  | the first fruit |"), std::string::npos)
      << doc;
}

}  // namespace
}  // namespace lagr::core
