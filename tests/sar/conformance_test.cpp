// The model conformance battery (tests/support/conformance.hpp) for the
// victim-search model: the paper's trial over the whole area (offboard), and
// an inspection of one footprint that may hold no victim (hybrid).
#include "support/conformance.hpp"

#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::test {

struct VictimSearchAreaTraits {
  static abt::sar::VictimSearchModel make() {
    return abt::sar::VictimSearchModel(abt::sar::make_problem(abt::sar::default_scenario()));
  }
  static constexpr std::size_t kWalks = 32;
  static constexpr std::size_t kWalkLength = 60;
};

struct VictimSearchInspectionTraits {
  static abt::sar::VictimSearchModel make() {
    abt::sar::SearchProblem problem = abt::sar::make_problem(abt::sar::default_scenario());
    problem.start = {12.0, 40.0, 10.0};  // beside the tree, low enough to crash into it
    problem.prior.kind = abt::sar::VictimPrior::Kind::footprint;
    problem.prior.footprint_at = problem.start;
    problem.prior.absent_probability = 0.3;
    return abt::sar::VictimSearchModel(std::move(problem));
  }
  static constexpr std::size_t kWalks = 32;
  static constexpr std::size_t kWalkLength = 60;
};

/// Offboard with the sweep action over the built-in lawnmower's legs.
struct VictimSearchSweepTraits {
  static abt::sar::VictimSearchModel make() {
    abt::sar::SearchProblem problem = abt::sar::make_problem(abt::sar::default_scenario());
    problem.settings.sweep_step = 8.0;
    problem.start = {2.0, 2.0, 16.0};
    problem.sweep = {{2.0, 2.0}, {2.0, 60.0}, {7.0, 60.0}, {7.0, 2.0}, {12.0, 2.0}, {12.0, 60.0}};
    return abt::sar::VictimSearchModel(std::move(problem));
  }
  static constexpr std::size_t kWalks = 32;
  static constexpr std::size_t kWalkLength = 60;
};

INSTANTIATE_TYPED_TEST_SUITE_P(VictimSearchArea, ModelConformance,
                               ::testing::Types<VictimSearchAreaTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(VictimSearchInspection, ModelConformance,
                               ::testing::Types<VictimSearchInspectionTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(VictimSearchSweep, ModelConformance,
                               ::testing::Types<VictimSearchSweepTraits>);

}  // namespace abt::test
