// The Foxglove server alone, against Foxglove's own protocol library from
// Node.js (tests/node/check_advertise.mjs): clients connect while channels
// are being added, as they do while a stack's topics appear. Each must get
// serverInfo first and then every channel once, and keep its connection
// (a server that wrote an advertisement during a client's handshake broke
// that connection).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "foxglove_server.hpp"
#include "support/process.hpp"

namespace daf::foxglove {
namespace {

TEST(FoxgloveServer, ClientsThatComeWhileChannelsAppearGetEveryChannelOnce) {
  Server server({"127.0.0.1", 0, 2, {}, "test"});
  const std::string url = "ws://127.0.0.1:" + std::to_string(server.port());
  constexpr int kChannels = 1500;
  std::thread adder([&] {
    for (int i = 0; i < kChannels; ++i) {
      server.add_channel({"t/" + std::to_string(i), "json", "x", "{}", "jsonschema"});
      std::this_thread::sleep_for(std::chrono::microseconds(800));
    }
  });
  const auto r = test::run_process({"/usr/bin/node", std::string(DAF_SOURCE_DIR) + "/tests/node/check_advertise.mjs", url, "25",
                                    std::to_string(kChannels)},
                                   120);
  adder.join();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("advertise ok"), std::string::npos) << r.output;
  EXPECT_EQ(server.stats().protocol_errors, 0u);
}

}  // namespace
}  // namespace daf::foxglove
