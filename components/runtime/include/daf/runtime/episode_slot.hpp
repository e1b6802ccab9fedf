#pragma once
// The latest message of one latched input, for the episode being played.
// A component acts on one current message per input, so a message that
// merely replaced the good one would lose it for good: a stale step, or a
// message naming another episode (a hostile or confused publisher), must
// never take its place. A message of another episode is held aside instead, because the
// next episode's first messages may arrive before its EpisodeStart; it
// becomes current if that episode starts, and is dropped (and said so)
// otherwise. Any message type with header().episode_id() and seq().
#include <cstdint>
#include <optional>
#include <string>

namespace daf::runtime {

// Why an EpisodeStart of episode `id` must not begin it after `current`
// ("" when it may). Episode ids only grow within a run (the simulator's
// seed * 100000 + index + 1), so an older one is stale or forged; the
// current one again (a restarted simulator's latched sample) is harmless.
inline std::string refuse_episode_start(std::optional<std::uint64_t> current, std::uint64_t id) {
  if (current && id < *current)
    return "episode_start: episode " + std::to_string(id) + " is older than the current " + std::to_string(*current);
  return {};
}

template <class T>
class EpisodeSlot {
 public:
  // Offers a message; returns why it was refused ("" when taken or held).
  // Until an episode is known every message is taken (a component started alone).
  std::string offer(const T& m) {
    const auto id = m.header().episode_id();
    if (!episode_ || id == *episode_) {
      if (current_ && current_->header().episode_id() == id && m.header().seq() < current_->header().seq())
        return "stale: step " + std::to_string(m.header().seq()) + " after step " + std::to_string(current_->header().seq()) +
               " of episode " + std::to_string(id);
      current_ = m;
      ++version_;
      return {};
    }
    // An older episode can only be stale: refused at once. A newer one is
    // held aside, never current unless its episode starts.
    if (id < *episode_) return "of episode " + std::to_string(id) + ", older than the current " + std::to_string(*episode_);
    std::string why;
    if (pending_ && pending_->header().episode_id() != id && pending_->header().episode_id() > *episode_)
      why = "dropped a message of episode " + std::to_string(pending_->header().episode_id()) + ", which never started";
    if (!pending_ || pending_->header().episode_id() != id || m.header().seq() >= pending_->header().seq()) pending_ = m;
    return why;
  }
  // A new episode started: a message held for it becomes current. Returns
  // why a held one was dropped ("" otherwise).
  std::string start(std::uint64_t episode) {
    if (episode_ && *episode_ == episode) return {};
    episode_ = episode;
    std::string why;
    if (current_ && current_->header().episode_id() != episode) current_.reset();
    if (pending_) {
      if (pending_->header().episode_id() == episode) {
        current_ = pending_;
        ++version_;
      } else {
        why = "dropped a message of episode " + std::to_string(pending_->header().episode_id()) + ", which never started";
      }
      pending_.reset();
    }
    return why;
  }
  const std::optional<T>& get() const { return current_; }
  // The current message if it is of `episode`, else null.
  const T* of(std::uint64_t episode) const {
    return current_ && current_->header().episode_id() == episode ? &*current_ : nullptr;
  }
  // Changes whenever another message becomes current (a resent one too).
  std::uint64_t version() const { return version_; }
  std::optional<std::uint64_t> episode() const { return episode_; }

 private:
  std::optional<std::uint64_t> episode_;
  std::optional<T> current_, pending_;
  std::uint64_t version_ = 0;
};

}  // namespace daf::runtime
