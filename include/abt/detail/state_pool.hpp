#pragma once
/// The solver's state pool: every distinct state that a stored history entry
/// uses, kept once and addressed by a 32-bit id. Entries hold ids, so a state
/// visited by many episodes costs its size once; the pool is also where a model
/// change (ABT's history repair) looks up the states a change affects.
///
/// The index is a small open-addressing table of ids (linear probing, load at
/// most one half) rather than a `std::unordered_set`: it makes no allocation per
/// state and the pool stays movable, since no functor points into it.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace abt::detail {

template <class State>
class StatePool {
 public:
  using Id = std::uint32_t;

  /// The id of `state`, adding it when it is new.
  Id intern(const State& state) {
    if ((states_.size() + 1) * 2 > slots_.size()) grow();
    const auto hash = static_cast<std::uint32_t>(std::hash<State>{}(state));
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = spread(hash) & mask;; i = (i + 1) & mask) {
      Slot& slot = slots_[i];
      if (slot.id_plus_one == 0) {
        states_.push_back(state);
        slot = Slot{static_cast<Id>(states_.size()), hash};
        return slot.id_plus_one - 1;
      }
      if (slot.hash == hash && states_[slot.id_plus_one - 1] == state) {
        return slot.id_plus_one - 1;
      }
    }
  }

  [[nodiscard]] const State& operator[](Id id) const { return states_[id]; }
  [[nodiscard]] std::size_t size() const { return states_.size(); }

  /// Empties the pool and gives its memory back.
  void reset() {
    std::vector<State>().swap(states_);
    std::vector<Slot>().swap(slots_);
  }

  /// Keeps only the states whose `live[id]` is true, in their order, and
  /// writes each old id's new id into `remap` (kept ids only).
  void compact(const std::vector<bool>& live, std::vector<Id>& remap) {
    remap.assign(states_.size(), 0);
    std::size_t kept = 0;
    for (std::size_t id = 0; id < states_.size(); ++id) {
      if (!live[id]) continue;
      remap[id] = static_cast<Id>(kept);
      if (kept != id) states_[kept] = std::move(states_[id]);
      ++kept;
    }
    states_.erase(states_.begin() + static_cast<std::ptrdiff_t>(kept), states_.end());
    std::vector<Slot>().swap(slots_);
    slots_.assign(std::max<std::size_t>(64, std::bit_ceil(kept * 2 + 2)), Slot{});
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t id = 0; id < kept; ++id) {
      const auto hash = static_cast<std::uint32_t>(std::hash<State>{}(states_[id]));
      std::size_t i = spread(hash) & mask;
      while (slots_[i].id_plus_one != 0) i = (i + 1) & mask;
      slots_[i] = Slot{static_cast<Id>(id + 1), hash};
    }
  }

  /// Bytes held (capacity, not size), for memory statistics.
  [[nodiscard]] std::size_t bytes() const {
    return states_.capacity() * sizeof(State) + slots_.capacity() * sizeof(Slot);
  }

 private:
  struct Slot {
    Id id_plus_one = 0;  ///< 0 marks an empty slot
    std::uint32_t hash = 0;
  };

  /// Fibonacci hashing: spreads weak hashes (std::hash of an int is the identity).
  static std::size_t spread(std::uint32_t hash) {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(hash) * 0x9e3779b97f4a7c15ULL) >>
                                    32);
  }

  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.empty() ? 64 : old.size() * 2, Slot{});
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.id_plus_one == 0) continue;
      std::size_t i = spread(s.hash) & mask;
      while (slots_[i].id_plus_one != 0) i = (i + 1) & mask;
      slots_[i] = s;
    }
  }

  std::vector<State> states_;
  std::vector<Slot> slots_;
};

}  // namespace abt::detail
