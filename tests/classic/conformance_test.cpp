// The model conformance battery (tests/support/conformance.hpp) for each
// classic model.
#include "abt/models/classic.hpp"
#include "support/conformance.hpp"

// The traits live in abt::test, beside the suite, so that the CTest names read
// "Tag.StepIsReproducibleFromCopiedRng<abt::test::TagTraits>".
namespace abt::test {

struct TigerTraits {
  static abt::models::Tiger make() { return {}; }
};

struct TagTraits {
  static abt::models::Tag make() { return {}; }
};

struct RockSample78Traits {
  static abt::models::RockSample make() { return {7, 8}; }
};

struct RockSample1111Traits {
  static abt::models::RockSample make() { return {11, 11}; }
  // Longer walks: the exit is further away, and sampling needs a rock's cell.
  static constexpr std::size_t kWalkLength = 60;
};

struct RockSample1515Traits {
  static abt::models::RockSample make() { return {15, 15}; }
  static constexpr std::size_t kWalkLength = 60;
};

/// Tiger with an observation key, so that the battery's key check runs on a
/// real model too (no classic model needs one).
class KeyedTiger : public abt::models::Tiger {
 public:
  int observation_key(const Observation& o) const { return static_cast<int>(o.heard); }
};
static_assert(abt::HasObservationKey<KeyedTiger>);

struct KeyedTigerTraits {
  static KeyedTiger make() { return {}; }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Tiger, ModelConformance, ::testing::Types<TigerTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(KeyedTiger, ModelConformance,
                               ::testing::Types<KeyedTigerTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(Tag, ModelConformance, ::testing::Types<TagTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample78, ModelConformance,
                               ::testing::Types<RockSample78Traits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample1111, ModelConformance,
                               ::testing::Types<RockSample1111Traits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample1515, ModelConformance,
                               ::testing::Types<RockSample1515Traits>);
}  // namespace abt::test
