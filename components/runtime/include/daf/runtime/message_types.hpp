#pragma once
// Every message type of the stack, once, for the tools that handle any of
// them by name (topic echo, record, play), the message fuzzer and the
// Python binding (python/src/dds_module.cpp).
#include <tuple>
#include <utility>

#include "daf/runtime/messages.hpp"

namespace daf::runtime {

template <class T>
struct MessageTag {
  using type = T;
};

using AllMessages = std::tuple<MessageTag<daf_msgs::Pose2D>, MessageTag<daf_msgs::BinauralAudio>, MessageTag<daf_msgs::RgbdFrame>,
                               MessageTag<daf_msgs::OccupancyGrid>, MessageTag<daf_msgs::SemanticGrid>,
                               MessageTag<daf_msgs::ObjectCandidates>, MessageTag<daf_msgs::LossMap>,
                               MessageTag<daf_msgs::SoundInference>, MessageTag<daf_msgs::AgentAction>,
                               MessageTag<daf_msgs::EpisodeStart>, MessageTag<daf_msgs::EpisodeStatus>,
                               MessageTag<daf_msgs::ComponentHealth>, MessageTag<daf_msgs::Blob>, MessageTag<daf_msgs::PlainBlob>>;
constexpr int kMessageTypes = std::tuple_size_v<AllMessages>;

namespace detail {
template <class F, std::size_t... I>
void visit_all(F& f, std::index_sequence<I...>) {
  (f(std::tuple_element_t<I, AllMessages>{}, static_cast<int>(I)), ...);
}
}  // namespace detail

// f(MessageTag<T>{}, index) for every type, in the order above.
template <class F>
void for_each_message_type(F&& f) {
  detail::visit_all(f, std::make_index_sequence<kMessageTypes>{});
}

}  // namespace daf::runtime
