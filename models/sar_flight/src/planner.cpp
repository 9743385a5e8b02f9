#include "abt/sar/flight/planner.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/solver.hpp"
#include "planner_setup.hpp"

namespace abt::sar {

namespace {

using WallClock = std::chrono::steady_clock;

double ms_between(WallClock::time_point from, WallClock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

}  // namespace

struct AbtPlanner::State {
  Scenario scenario;
  PlannerBudget budget;
  std::uint64_t seed = 0;
  std::uint64_t starts = 0;
  std::optional<Solver<VictimSearchModel>> solver;

  Solver<VictimSearchModel>& started() {
    if (!solver) detail::raise<LogicError>("AbtPlanner: start() was not called");
    return *solver;
  }
  [[nodiscard]] const Solver<VictimSearchModel>& started() const {
    if (!solver) detail::raise<LogicError>("AbtPlanner: start() was not called");
    return *solver;
  }
};

AbtPlanner::AbtPlanner(const Scenario& scenario, PlannerBudget budget, std::uint64_t seed)
    : state_(std::make_unique<State>()) {
  state_->scenario = scenario;
  state_->budget = budget;
  state_->seed = seed;
}

AbtPlanner::~AbtPlanner() = default;

void AbtPlanner::start(const VictimPrior& prior, const Eigen::Vector3d& uav,
                       std::shared_ptr<const FootprintMap> seen, std::size_t max_steps,
                       std::span<const Eigen::Vector2d> sweep, std::stop_token stop) {
  const Scenario& scenario = state_->scenario;
  SearchProblem problem = make_problem(scenario);
  if (seen) problem.seen = std::move(seen);
  problem.prior = prior;
  problem.start = uav;
  if (scenario.settings.sweep_step > 0.0 && sweep.size() >= 2) {
    problem.sweep.assign(sweep.begin(), sweep.end());
  }
  problem.settings.max_time = std::min(
      scenario.settings.max_time, static_cast<double>(max_steps) * scenario.settings.time_step);
  const PlannerBudget& budget = state_->budget;
  state_->solver.reset();
  state_->solver.emplace(
      VictimSearchModel(std::move(problem)),
      detail::planner_options(budget, derive_seed(state_->seed, ++state_->starts)));
  Budget boot = budget.boot_wall.count() > 0 ? Budget::wall(budget.boot_wall)
                                             : Budget::episodes(budget.boot_episodes);
  (void)state_->solver->improve(boot.with_stop(std::move(stop)));
}

Move AbtPlanner::best_action() const {
  return state_->solver ? state_->solver->best_action().value_or(Move::hover) : Move::hover;
}

SearchPlanner::StepResult AbtPlanner::step(Move action, const SearchObservation& o,
                                           std::span<const SearchChange> seen,
                                           WallClock::time_point deadline, std::stop_token stop) {
  Solver<VictimSearchModel>& solver = state_->started();
  StepResult result;
  const WallClock::time_point update_start = WallClock::now();
  auto start = update_start;
  const UpdateResult update = solver.update(action, o);
  result.update = std::string(to_string(update.status));
  result.particles = update.particles;
  result.update_ms = ms_between(start, WallClock::now());
  if (update.status == UpdateStatus::depleted) {
    result.depleted = true;
    return result;
  }
  if (!seen.empty()) {
    start = WallClock::now();
    const std::vector<SearchChange> changes(seen.begin(), seen.end());
    result.episodes_repaired = solver.apply_changes(changes).episodes_repaired;
    result.repair_ms = ms_between(start, WallClock::now());
  }
  const PlannerBudget& budget = state_->budget;
  // Against the wall clock a step's budget counts from the update's start
  // (planning gets what the update and the repair left of it); either way
  // planning ends by the deadline.
  if (budget.step_wall.count() > 0) deadline = std::min(deadline, update_start + budget.step_wall);
  if (stop.stop_requested() || WallClock::now() >= deadline) return result;
  // Episodes count only without a wall budget; the deadline bounds both.
  Budget plan = Budget::episodes(budget.step_wall.count() > 0 ? 0 : budget.step_episodes);
  if (deadline != WallClock::time_point::max()) plan.deadline = deadline;
  result.episodes = solver.improve(plan.with_stop(std::move(stop))).episodes;
  return result;
}

double AbtPlanner::absent_share() const { return detail::absent_share(state_->started()); }

std::vector<SearchState> AbtPlanner::belief() const { return state_->started().root_particles(); }

const VictimSearchModel& AbtPlanner::model() const { return state_->started().model(); }

}  // namespace abt::sar
