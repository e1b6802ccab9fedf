#pragma once
// The inputs of one episode step, joined for one callback on a worker thread
// of its own: in the spirit of Cyber RT's fused component (one Proc over
// several channels), for lockstep episodes. A component declares its latched
// inputs (latch), feeds each from its subscriber (feeder), feeds the
// EpisodeStarts to start(), and names the input whose every new message is a
// step (run). The join does the episode bookkeeping once: an older
// EpisodeStart is refused, every input moves to the new episode, a message of
// another episode is held or dropped (episode_slot.hpp), and each refusal is
// reported with the input's name. The step callback runs without the lock, so
// the subscribers are never held up behind it; what it reads of the other
// inputs it reads through its Step, under the lock.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <daf_msgs/Episode.h>

#include "daf/runtime/episode_slot.hpp"

namespace daf::runtime {

class StepJoin {
  struct Input {
    Input(std::string n, bool r) : name(std::move(n)), reports(r) {}
    virtual ~Input() = default;
    virtual std::string start(std::uint64_t episode) = 0;
    std::string name;
    bool reports;
  };

 public:
  class Step;
  template <class T>
  class Latch : public Input {
   public:
    using Input::Input;
    std::string start(std::uint64_t episode) override { return slot_.start(episode); }

   private:
    friend class StepJoin;
    friend class StepJoin::Step;
    EpisodeSlot<T> slot_;
  };
  using Report = std::function<void(const std::string&)>;

  // `report` says what was refused; `cancelled` (the component's shutdown)
  // ends the worker and every wait as stop() does.
  StepJoin(Report report, std::function<bool()> cancelled) : report_(std::move(report)), cancelled_(std::move(cancelled)) {}
  ~StepJoin() { stop(); }
  StepJoin(const StepJoin&) = delete;
  StepJoin& operator=(const StepJoin&) = delete;

  // Declared before run(); the reference stays valid as long as the join.
  // An input that only copies some of another's messages (reports false)
  // leaves their refusals to that one, so none is said twice.
  template <class T>
  Latch<T>& latch(const std::string& name, bool reports = true) {
    auto in = std::make_unique<Latch<T>>(name, reports);
    auto& ref = *in;
    const std::lock_guard<std::mutex> lock(mutex_);
    inputs_.push_back(std::move(in));
    return ref;
  }

  // Offers a message to its input; a refusal is reported.
  template <class T>
  void offer(Latch<T>& in, const T& m) {
    std::string why;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      why = in.slot_.offer(m);
    }
    if (!why.empty() && in.reports) report_(in.name + ": " + why);
    changed_.notify_all();
  }
  // The subscriber callback that feeds `in`.
  template <class T>
  std::function<void(const T&)> feeder(Latch<T>& in) {
    return [this, &in](const T& m) { offer(in, m); };
  }

  // An EpisodeStart: every input moves to its episode, unless it is older
  // than the current one (refuse_episode_start), which is reported.
  void start(const daf_msgs::EpisodeStart& m) {
    std::vector<std::string> dropped;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto id = m.header().episode_id();
      if (auto why = refuse_episode_start(episode_, id); !why.empty()) {
        dropped.push_back(why);
      } else {
        episode_ = id;
        start_ = m;
        for (auto& in : inputs_)
          if (auto dropped_why = in->start(id); !dropped_why.empty() && in->reports) dropped.push_back(in->name + ": " + dropped_why);
      }
    }
    for (const auto& d : dropped) report_(d);
    changed_.notify_all();
  }

  // Starts the worker: `on_step(step, message)` once for each message that
  // becomes current on `trigger` (a resent one too: the callback tells a
  // repeated step by its seq). An exception the callback lets out is
  // reported, and the next step is served.
  template <class T>
  void run(Latch<T>& trigger, std::function<void(Step&, const T&)> on_step);

  // Ends the waits and the worker, and joins it (idempotent).
  void stop() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    if (worker_.joinable() && worker_.get_id() != std::this_thread::get_id()) worker_.join();
  }

 private:
  bool ending() const { return stopping_ || cancelled_(); }  // under mutex_

  Report report_;
  std::function<bool()> cancelled_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::unique_ptr<Input>> inputs_;
  std::optional<std::uint64_t> episode_;               // the latest EpisodeStart taken
  std::optional<daf_msgs::EpisodeStart> start_;
  bool stopping_ = false;
  std::thread worker_;
};

// One step, as its callback sees it. of() and episode_start() read under the
// join's lock: call them inside locked() or a wait predicate only.
class StepJoin::Step {
 public:
  Step(StepJoin& join, std::uint64_t episode) : join_(join), episode_(episode) {}
  std::uint64_t episode() const { return episode_; }

  // The current message of `in` if it is of this step's episode, else null.
  template <class T>
  const T* of(const Latch<T>& in) const {
    held();
    return in.slot_.of(episode_);
  }
  // The latest message of `in`, whatever its episode (none before the first).
  template <class T>
  const std::optional<T>& latest(const Latch<T>& in) const {
    held();
    return in.slot_.get();
  }
  // This episode's EpisodeStart, if it came.
  const daf_msgs::EpisodeStart* episode_start() const {
    held();
    return join_.start_ && join_.start_->header().episode_id() == episode_ ? &*join_.start_ : nullptr;
  }
  // Another episode started after this step's (its inputs will not come).
  bool superseded() const {
    held();
    return join_.episode_ && *join_.episode_ != episode_;
  }
  // The join is stopping, or the component shutting down.
  bool ended() const {
    held();
    return join_.ending();
  }

  // Runs `f` under the join's lock and returns what it returns.
  template <class F>
  auto locked(F&& f) {
    const std::unique_lock<std::mutex> lock(join_.mutex_);
    const Held h(*this);
    return f();
  }
  // Waits up to `timeout_s` for `ready` (evaluated under the lock, at each
  // offer); false on timeout, stop or shutdown.
  bool wait(double timeout_s, const std::function<bool()>& ready) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(timeout_s, 1e6)));
    std::unique_lock<std::mutex> lock(join_.mutex_);
    const Held h(*this);
    while (!ready()) {
      if (join_.ending() || Clock::now() >= deadline) return false;
      // Bounded: the shutdown flag is not a condition of the join.
      join_.changed_.wait_until(lock, std::min<Clock::time_point>(deadline, Clock::now() + std::chrono::milliseconds(50)));
    }
    return true;
  }

 private:
  struct Held {
    explicit Held(Step& step) : s(step) { s.held_ = true; }
    ~Held() { s.held_ = false; }
    Step& s;
  };
  void held() const {
    if (!held_) throw std::logic_error("StepJoin::Step: an input read outside locked() or wait()");
  }
  StepJoin& join_;
  std::uint64_t episode_;
  bool held_ = false;
};

template <class T>
void StepJoin::run(Latch<T>& trigger, std::function<void(Step&, const T&)> on_step) {
  worker_ = std::thread([this, &trigger, on_step = std::move(on_step)] {
    std::optional<std::uint64_t> handled;  // trigger.slot_.version() of the last step served
    for (;;) {
      std::optional<T> m;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        while (!ending() && !(trigger.slot_.get() && handled != trigger.slot_.version()))
          changed_.wait_for(lock, std::chrono::milliseconds(50));
        if (ending()) return;
        handled = trigger.slot_.version();
        m = trigger.slot_.get();
      }
      Step step(*this, m->header().episode_id());
      try {
        on_step(step, *m);
      } catch (const std::exception& e) {
        report_(trigger.name + " seq " + std::to_string(m->header().seq()) + " of episode " +
                std::to_string(m->header().episode_id()) + ": " + e.what());
      }
    }
  });
}

}  // namespace daf::runtime
