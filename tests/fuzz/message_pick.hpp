#pragma once
// The message fuzzer's first byte picks one of the stack's message types
// (tools/dafctl/message_types.hpp): f(T{}) for that one.
#include "message_types.hpp"

namespace daf::fuzz {

constexpr int kMessageTypes = dafctl::kMessageTypes;

template <class F>
void with_message_type(int index, F&& f) {
  dafctl::for_each_message_type([&](auto tag, int i) {
    using T = typename decltype(tag)::type;
    if (i == index % kMessageTypes) f(T{});
  });
}

}  // namespace daf::fuzz
