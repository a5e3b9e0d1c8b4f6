#include "logic/state_space.h"

#include <algorithm>
#include <cstring>
#include <deque>

#include "core/error.h"

namespace dvr::logic {
namespace {
constexpr std::uint32_t kEmptySlot = 0xFFFFFFFFu;

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}
}  // namespace

StateSpace::StateSpace(const Task& task) : task_(task), words_(task.words()) {
  table_.assign(64, kEmptySlot);
  scratch_.assign(words_, 0);
  initial_ = intern(task.initial_state());
}

std::uint64_t StateSpace::hash(const Word* bits) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (int i = 0; i < words_; ++i) h = mix(h ^ bits[i]);
  return h;
}

void StateSpace::grow_table() {
  std::vector<std::uint32_t> bigger(table_.size() * 2, kEmptySlot);
  const std::size_t mask = bigger.size() - 1;
  for (std::uint32_t id : table_) {
    if (id == kEmptySlot) continue;
    std::size_t slot = hash(bits(id)) & mask;
    while (bigger[slot] != kEmptySlot) slot = (slot + 1) & mask;
    bigger[slot] = id;
  }
  table_.swap(bigger);
}

StateId StateSpace::intern(const Word* state) {
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = hash(state) & mask;
  while (table_[slot] != kEmptySlot) {
    StateId id = table_[slot];
    if (std::memcmp(bits(id), state, sizeof(Word) * words_) == 0) return id;
    slot = (slot + 1) & mask;
  }
  DVR_DEMAND(goal_.size() < kEmptySlot - 1, "too many symbolic states");
  StateId id = static_cast<StateId>(goal_.size());
  bits_.insert(bits_.end(), state, state + words_);
  goal_.push_back(task_.is_goal(state) ? 1 : 0);
  cache_.emplace_back();
  table_[slot] = id;
  if (goal_.size() * 2 > table_.size()) grow_table();
  return id;
}

void StateSpace::compute_successors(StateId s) {
  Cache c;
  c.begin = static_cast<std::uint32_t>(edges_.size());
  if (!goal_[s]) {
    // Copy: interning below may reallocate bits_.
    std::vector<Word> parent(bits(s), bits(s) + words_);
    task_.applicable_actions(parent.data(), applicable_);
    for (ActionId a : applicable_) {
      task_.apply(parent.data(), a, scratch_.data());
      StateId t = intern(scratch_.data());
      edges_.push_back(Edge{a, t});
      if (goal_[t]) ++c.goal_count;
    }
  }
  c.count = static_cast<std::uint32_t>(edges_.size()) - c.begin;
  c.computed = true;
  cache_[s] = c;
}

StateSpace::EdgeRange StateSpace::successors(StateId s) {
  if (!cache_[s].computed) compute_successors(s);
  const Edge* first = edges_.data() + cache_[s].begin;
  return EdgeRange{first, first + cache_[s].count};
}

std::uint32_t StateSpace::goal_successors(StateId s) {
  if (!cache_[s].computed) compute_successors(s);
  return cache_[s].goal_count;
}

void StateSpace::compute_goal_distances(StateId root, int horizon) {
  DVR_DEMAND(horizon >= 0 && horizon < kUnreachable, "horizon = " << horizon);
  // Forward: every state within `horizon` steps, expanded when closer than `horizon`.
  std::vector<std::uint16_t> depth(size(), kUnreachable);
  std::vector<StateId> order;
  std::deque<StateId> queue;
  depth[root] = 0;
  queue.push_back(root);
  while (!queue.empty()) {
    StateId s = queue.front();
    queue.pop_front();
    order.push_back(s);
    if (depth[s] >= horizon || goal_[s]) continue;
    auto range = successors(s);
    std::size_t begin = range.begin - edges_.data();
    std::size_t count = range.size();
    if (depth.size() < size()) depth.resize(size(), kUnreachable);
    for (std::size_t e = begin; e < begin + count; ++e) {
      StateId t = edges_[e].target;
      if (depth[t] == kUnreachable) {
        depth[t] = static_cast<std::uint16_t>(depth[s] + 1);
        queue.push_back(t);
      }
    }
  }
  // Backward: multi-source shortest paths from the goal states over the explored edges.
  distance_.assign(size(), kUnreachable);
  std::vector<std::uint32_t> offsets(size() + 1, 0);
  for (StateId s : order) {
    if (!cache_[s].computed || depth[s] >= horizon) continue;
    for (std::uint32_t e = cache_[s].begin; e < cache_[s].begin + cache_[s].count; ++e) ++offsets[edges_[e].target + 1];
  }
  for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  std::vector<StateId> preds(offsets.back());
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (StateId s : order) {
    if (!cache_[s].computed || depth[s] >= horizon) continue;
    for (std::uint32_t e = cache_[s].begin; e < cache_[s].begin + cache_[s].count; ++e) preds[fill[edges_[e].target]++] = s;
  }
  queue.clear();
  for (StateId s : order) {
    if (goal_[s]) {
      distance_[s] = 0;
      queue.push_back(s);
    }
  }
  while (!queue.empty()) {
    StateId t = queue.front();
    queue.pop_front();
    if (distance_[t] >= horizon) continue;
    for (std::uint32_t i = offsets[t]; i < offsets[t + 1]; ++i) {
      StateId s = preds[i];
      if (distance_[s] == kUnreachable) {
        distance_[s] = static_cast<std::uint16_t>(distance_[t] + 1);
        queue.push_back(s);
      }
    }
  }
}

std::size_t StateSpace::memory_bytes() const {
  return bits_.capacity() * sizeof(Word) + goal_.capacity() + cache_.capacity() * sizeof(Cache) +
         edges_.capacity() * sizeof(Edge) + table_.capacity() * sizeof(std::uint32_t) +
         distance_.capacity() * sizeof(std::uint16_t);
}

}  // namespace dvr::logic
