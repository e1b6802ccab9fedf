#pragma once
// The message fuzzer's first byte picks one of the stack's message types
// (daf/runtime/message_types.hpp): f(T{}) for that one.
#include "daf/runtime/message_types.hpp"

namespace daf::fuzz {

constexpr int kMessageTypes = runtime::kMessageTypes;

template <class F>
void with_message_type(int index, F&& f) {
  runtime::for_each_message_type([&](auto tag, int i) {
    using T = typename decltype(tag)::type;
    if (i == index % kMessageTypes) f(T{});
  });
}

}  // namespace daf::fuzz
