#pragma once
// A server of the Foxglove WebSocket protocol (subprotocol
// foxglove.websocket.v1, https://github.com/foxglove/ws-protocol), which
// Foxglove and Lichtblick speak, on Boost.Beast, and a plain HTTP server of
// a few embedded files on the same port (the web view). No DDS here: dafctl
// foxglove (foxglove_commands.cpp) feeds it the stack's topics.
//
// What it does of the protocol: serverInfo, advertise (every channel, to
// each client as it connects and as channels are added), subscribe and
// unsubscribe, Message Data frames (opcode 1), and status messages for what
// a client got wrong. A client that sends garbage gets a status error and
// stays connected; one that falls behind loses its oldest queued messages
// of a channel (counted), never the stack's time.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

namespace daf::foxglove {

struct Channel {
  std::string topic;
  std::string encoding;         // "cdr" or "json"
  std::string schema_name;      // "daf_msgs::RgbdFrame", "foxglove.RawImage"
  std::string schema;           // the IDL text, or a JSON Schema
  std::string schema_encoding;  // "omgidl" or "jsonschema"
  // A latched channel keeps its last message for each client that subscribes
  // later (the stack's once-per-episode topics: the loss map, the belief).
  bool latched = false;
};

struct ServerOptions {
  std::string bind = "127.0.0.1";  // loopback unless told otherwise
  int port = 8765;                 // 0: any free port (port() tells which)
  std::size_t queue_per_channel = 2;               // messages queued per client and channel before the oldest is dropped
  std::map<std::string, std::string> http_files;   // "/index.html" -> its content; "/" serves "/index.html"
  std::string name = "daf_stack dafctl foxglove";
};

struct ServerStats {
  std::uint64_t clients = 0;          // connected now
  std::uint64_t connections = 0;      // ever
  std::uint64_t sent = 0;             // Message Data frames written
  std::uint64_t dropped = 0;          // queued for a slow client and dropped
  std::uint64_t protocol_errors = 0;  // client messages answered with a status error
  std::uint64_t http_requests = 0;
};

class Server {
 public:
  // Listens at once (a busy port or a bad address is a std::runtime_error naming it) and serves on a thread of its own.
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  // Adds and advertises a channel; returns its id.
  std::uint32_t add_channel(const Channel& channel);
  // The payload goes to every client subscribed to `channel` (and, on a
  // latched channel, to those that subscribe later). Never blocks.
  void publish(std::uint32_t channel, std::uint64_t timestamp_ns, std::shared_ptr<const std::string> payload);
  // Whether any client is subscribed to `channel` (so the caller can skip converting for no one).
  bool subscribed(std::uint32_t channel) const;
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace daf::foxglove
