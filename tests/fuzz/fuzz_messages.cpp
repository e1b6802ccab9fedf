// What a hostile publisher can send: arbitrary bytes as the serialized
// payload of any message type, deserialized exactly as a DataReader does it
// (the generated type support) and then validated as every component does
// before use. Either step may refuse it; neither may crash, hang or
// allocate without bound.
#include <cstdint>
#include <cstring>

#include "daf/runtime/message_validation.hpp"
#include "message_pick.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  daf::fuzz::with_message_type(data[0], [&](auto msg) {
    using T = decltype(msg);
    typename daf::runtime::MessageTraits<T>::TypeSupport type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
    std::memcpy(payload.data, data + 1, size - 1);
    payload.length = static_cast<std::uint32_t>(size - 1);
    if (type.deserialize(&payload, &msg)) (void)daf::runtime::validate_message(msg);
  });
  return 0;
}
