#pragma once
/// The belief and the planning of the flight controller's planner steps.
/// AbtPlanner is the real one (ABT, abt::Solver, on the VictimSearchModel);
/// tests wrap it to make it slow or make it fail. The controller calls one
/// method at a time, never two at once.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stop_token>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/flight.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/footprint_map.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar {

class SearchPlanner {
 public:
  virtual ~SearchPlanner() = default;
  /// Starts planning anew: the UAV at `uav` (inside the area and altitude
  /// limits), the victim as `prior` says, `seen` the ground seen so far, a
  /// horizon of `max_steps` planner steps (and t_max), and `sweep` the rest
  /// of the survey path that the sweep action may fly (empty: none; used
  /// when the scenario's planner.sweep_step is positive); then the boot
  /// planning, until its budget is spent or `stop`.
  virtual void start(const VictimPrior& prior, const Eigen::Vector3d& uav,
                     std::shared_ptr<const FootprintMap> seen, std::size_t max_steps,
                     std::span<const Eigen::Vector2d> sweep, std::stop_token stop) = 0;
  /// The action to fly next (hover when the planner has none).
  [[nodiscard]] virtual Move best_action() const = 0;
  struct StepResult {
    std::string update;  ///< the update's status (abt::to_string(UpdateStatus))
    bool depleted = false;
    std::size_t episodes = 0;
    std::size_t particles = 0;
    std::size_t episodes_repaired = 0;
    double update_ms = 0.0;
    double repair_ms = 0.0;
  };
  /// The belief update for `action` flown and `o` seen, the repair for the
  /// ground seen during the step, then planning until `deadline` (wall
  /// clock; time_point::max() for none) or `stop`.
  virtual StepResult step(Move action, const SearchObservation& o,
                          std::span<const SearchChange> seen,
                          std::chrono::steady_clock::time_point deadline, std::stop_token stop) = 0;
  /// The share of the belief's particles without a victim.
  [[nodiscard]] virtual double absent_share() const = 0;
  /// The belief's particles (for pictures).
  [[nodiscard]] virtual std::vector<SearchState> belief() const = 0;
  /// The planner's model (for setpoints and the obstacle flag).
  [[nodiscard]] virtual const VictimSearchModel& model() const = 0;
};

/// ABT (abt::Solver) on the VictimSearchModel, with the budget of `budget`:
/// episode counts when its wall fields are zero (each capped by the step's
/// deadline), else wall-clock time. Each start() plans with a seed derived
/// from `seed` and the number of starts so far.
class AbtPlanner final : public SearchPlanner {
 public:
  AbtPlanner(const Scenario& scenario, PlannerBudget budget, std::uint64_t seed);
  ~AbtPlanner() override;
  AbtPlanner(const AbtPlanner&) = delete;
  AbtPlanner& operator=(const AbtPlanner&) = delete;

  void start(const VictimPrior& prior, const Eigen::Vector3d& uav,
             std::shared_ptr<const FootprintMap> seen, std::size_t max_steps,
             std::span<const Eigen::Vector2d> sweep, std::stop_token stop) override;
  [[nodiscard]] Move best_action() const override;
  StepResult step(Move action, const SearchObservation& o, std::span<const SearchChange> seen,
                  std::chrono::steady_clock::time_point deadline, std::stop_token stop) override;
  [[nodiscard]] double absent_share() const override;
  [[nodiscard]] std::vector<SearchState> belief() const override;
  [[nodiscard]] const VictimSearchModel& model() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace abt::sar
