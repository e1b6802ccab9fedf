#pragma once
// A message's CDR bytes, exactly as the type support puts them on the wire
// (encapsulation header included), and back: what recordings hold and the
// Foxglove bridge forwards.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "daf/runtime/errors.hpp"
#include "daf/runtime/message_types.hpp"

namespace daf::dafctl {

template <class T>
std::vector<std::uint8_t> to_cdr(const T& m) {
  typename runtime::MessageTraits<T>::TypeSupport type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&m))());
  if (!type.serialize(const_cast<T*>(&m), &payload)) throw config::ConfigError("cannot serialize a message");
  return {payload.data, payload.data + payload.length};
}

template <class T>
bool from_cdr(const std::vector<std::uint8_t>& bytes, T& m) {
  typename runtime::MessageTraits<T>::TypeSupport type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, &m);
}

}  // namespace daf::dafctl
