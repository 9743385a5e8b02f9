#pragma once
/// Particle replenishment: after `Solver::update` re-roots the tree, the new
/// root holds the particles that episodes happened to leave there, often too
/// few to plan from. They are topped up with states consistent with the action
/// taken and the observation received, drawn from the old root's states (the
/// prior), in three stages, each only while particles are missing:
/// 1. rejection: step a prior state, keep the next state when the step's
///    observation has the received key;
/// 2. likelihood weighting, for models with `observation_likelihood`: step
///    prior states, weight each next state by p(o | a, s'), and resample;
/// 3. the model's own `generate_particles`, for models that offer it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "abt/detail/format.hpp"
#include "abt/detail/search.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt::detail {

/// The prior of a replenishment: the states of the current root, taken before
/// `update` prunes it, with multiplicity. The initial belief is known exactly:
/// there, fresh samples from it are added (at least `min_particles`) rather
/// than relying on the particles that happened to be stored.
template <class Model>
std::vector<typename Model::State> replenishment_prior(Search<Model>& s,
                                                       std::size_t min_particles) {
  std::vector<typename Model::State> previous = s.tree.root_particles();
  if (s.at_initial_belief) {
    const std::size_t extra = std::max(min_particles, previous.size());
    for (std::size_t i = 0; i < extra; ++i) previous.push_back(s.model.sample_initial_state(s.rng));
  }
  return previous;
}

/// Stage 1: up to `wanted` particles by rejection, with at most
/// `attempts_per_particle` model steps per particle wanted. Returns how many
/// were added.
template <class Model>
std::size_t replenish_by_rejection(Search<Model>& s,
                                   const std::vector<typename Model::State>& previous,
                                   const typename Model::Action& action,
                                   const ObservationKey<Model>& key, std::size_t wanted,
                                   std::size_t attempts_per_particle) {
  constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
  const std::size_t attempts =
      attempts_per_particle > kMax / wanted ? kMax : wanted * attempts_per_particle;
  std::size_t added = 0;
  for (std::size_t i = 0; i < attempts && added < wanted; ++i) {
    const auto& state = previous[uniform_index(s.rng, previous.size())];
    if (s.model.is_terminal(state)) continue;
    auto st = s.model.step(state, action, s.rng);
    if (s.key_of(st.observation) == key) {
      s.tree.add_particle(st.next_state);
      ++added;
    }
  }
  return added;
}

/// Stage 2: particles by likelihood weighting: `wanted` prior states are
/// propagated through the model, weighted by p(o | a, s'), and resampled
/// systematically. With `thin` (the model generates particles of its own,
/// stage 3), only as many as the weights support are added: their effective
/// sample size, (sum w)^2 / sum w^2, at most `wanted`. A prior that explains
/// the observation through one or two far-off states then adds a particle or
/// two, not `wanted` copies of them, and the model's generation the rest.
/// Returns how many were added (none when every weight was zero).
template <class Model>
std::size_t replenish_weighted(Search<Model>& s,
                               const std::vector<typename Model::State>& previous,
                               const typename Model::Action& action,
                               const typename Model::Observation& observation,
                               std::size_t wanted, bool thin) {
  std::vector<typename Model::State> candidates;
  std::vector<double> weights;
  candidates.reserve(wanted);
  weights.reserve(wanted);
  double total = 0.0;
  double largest = 0.0;
  for (std::size_t i = 0; i < wanted; ++i) {
    const auto& state = previous[uniform_index(s.rng, previous.size())];
    if (s.model.is_terminal(state)) continue;
    auto st = s.model.step(state, action, s.rng);
    const double w =
        static_cast<double>(s.model.observation_likelihood(st.next_state, action, observation));
    if (!(w >= 0.0) || !std::isfinite(w)) {
      raise<ModelError>("abt::Solver: observation_likelihood() returned " + format_number(w));
    }
    if (w == 0.0) continue;
    total += w;
    largest = std::max(largest, w);
    weights.push_back(w);
    candidates.push_back(std::move(st.next_state));
  }
  if (total <= 0.0) return 0;
  std::size_t count = wanted;
  if (thin) {
    // Over the weights scaled by the largest, whose squares cannot underflow.
    double sum = 0.0;
    double squares = 0.0;
    for (const double w : weights) {
      sum += w / largest;
      squares += (w / largest) * (w / largest);
    }
    const double effective = sum * sum / squares;
    count = std::min(wanted, static_cast<std::size_t>(std::ceil(effective - 1e-9)));
  }
  const double stride = total / static_cast<double>(count);
  double target = uniform01(s.rng) * stride;
  std::size_t j = 0;
  double reached = weights[0];  // the weights up to candidate j, summed as total was
  for (std::size_t i = 0; i < count; ++i, target += stride) {
    while (j + 1 < weights.size() && reached < target) reached += weights[++j];
    s.tree.add_particle(candidates[j]);
  }
  return count;
}

/// Tops the root up with `wanted` states consistent with taking `action` and
/// receiving `observation` (whose key is `key`), by the stages above. The
/// root may still be short when all of them fall short. If the model throws,
/// the particles added so far stay.
template <class Model>
void replenish(Search<Model>& s, const std::vector<typename Model::State>& previous,
               const typename Model::Action& action,
               const typename Model::Observation& observation, const ObservationKey<Model>& key,
               std::size_t wanted, std::size_t attempts_per_particle) {
  std::size_t added = 0;
  if (!previous.empty()) {
    added = replenish_by_rejection(s, previous, action, key, wanted, attempts_per_particle);
  }
  if constexpr (HasObservationLikelihood<Model>) {
    if (added < wanted && !previous.empty()) {
      added += replenish_weighted(s, previous, action, observation, wanted - added,
                                  HasParticleGeneration<Model>);
    }
  }
  if constexpr (HasParticleGeneration<Model>) {
    if (added < wanted) {
      std::vector<typename Model::State> generated = s.model.generate_particles(
          std::span<const typename Model::State>(previous), action, observation, wanted - added,
          s.rng);
      for (auto& state : generated) {
        if (added == wanted) break;
        s.tree.add_particle(state);
        ++added;
      }
    }
  }
  (void)observation;
}

}  // namespace abt::detail
