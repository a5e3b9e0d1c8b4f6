#include "core/registry.h"

#include <gtest/gtest.h>

namespace dvr::core {
namespace {

struct Animal {
  virtual ~Animal() = default;
  virtual int legs() const = 0;
};
struct Dog : Animal {
  int legs() const override { return 4; }
};
struct Bird : Animal {
  explicit Bird(int n) : n_(n) {}
  int legs() const override { return n_; }
  int n_;
};

TEST(Registry, CreatesByNameAndListsSortedNames) {
  Registry<Animal, int> registry("animal");
  registry.add("dog", [](int) { return std::make_unique<Dog>(); });
  registry.add("bird", [](int n) { return std::make_unique<Bird>(n); });
  EXPECT_EQ(registry.create("dog", 0)->legs(), 4);
  EXPECT_EQ(registry.create("bird", 2)->legs(), 2);
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"bird", "dog"}));
}

TEST(Registry, UnknownNameListsKnownOnes) {
  Registry<Animal> registry("animal");
  registry.add("dog", [] { return std::make_unique<Dog>(); });
  try {
    registry.create("cat", InputLocation{"zoo.yaml", 3, 0, "pet"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "zoo.yaml:3: pet: unknown animal 'cat' (known: dog)");
  }
}

TEST(Registry, DuplicateRegistrationIsAProgrammingError) {
  Registry<Animal> registry("animal");
  registry.add("dog", [] { return std::make_unique<Dog>(); });
  EXPECT_THROW(registry.add("dog", [] { return std::make_unique<Dog>(); }), InternalError);
}

}  // namespace
}  // namespace dvr::core
