// The model conformance battery (tests/support/conformance.hpp) for each
// classic model.
#include "support/conformance.hpp"
#include "abt/models/classic.hpp"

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

/// The models after changes (abt/change.hpp): the battery on a changed map,
/// where the walls, the rocks and their values are no longer the standard ones.
struct ChangedTagTraits {
  static abt::models::Tag make() {
    abt::models::Tag tag;
    using abt::models::TagChange;
    tag.apply_change(TagChange::add_obstacles({3, 6}, {4, 6}));
    tag.apply_change(TagChange::remove_obstacles({0, 0}, {2, 0}));
    tag.apply_change(TagChange::add_obstacles({4, 2}, {4, 3}));
    return tag;
  }
};

struct ChangedRockSample78Traits {
  static abt::models::RockSample make() {
    abt::models::RockSample model(7, 8);
    using abt::models::RockSampleChange;
    model.apply_change(RockSampleChange::rock_value(2, 25.0));
    model.apply_change(RockSampleChange::rock_value(6, -3.0));
    model.apply_change(RockSampleChange::move_rock(5, {4, 4}));
    model.apply_change(RockSampleChange::forbid_cells({1, 1}, {2, 1}));
    model.apply_change(RockSampleChange::forbid_cells({3, 0}, {3, 0}));  // the start cell
    model.apply_change(RockSampleChange::forbid_cells({0, 4}, {6, 4}));  // a whole column
    model.apply_change(RockSampleChange::allow_cells({5, 4}, {5, 4}));
    return model;
  }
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
INSTANTIATE_TYPED_TEST_SUITE_P(KeyedTiger, ModelConformance, ::testing::Types<KeyedTigerTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(Tag, ModelConformance, ::testing::Types<TagTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample78, ModelConformance,
                               ::testing::Types<RockSample78Traits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample1111, ModelConformance,
                               ::testing::Types<RockSample1111Traits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample1515, ModelConformance,
                               ::testing::Types<RockSample1515Traits>);
INSTANTIATE_TYPED_TEST_SUITE_P(ChangedTag, ModelConformance, ::testing::Types<ChangedTagTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(ChangedRockSample78, ModelConformance,
                               ::testing::Types<ChangedRockSample78Traits>);
}  // namespace abt::test
