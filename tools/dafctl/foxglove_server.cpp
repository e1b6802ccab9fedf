#include "foxglove_server.hpp"

// GCC's optimiser warns of null dereferences inside Asio's scheduler as it
// inlines it here (-Wnull-dereference ignores that they are in system headers).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <deque>
#include <future>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace daf::foxglove {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::size_t kMaxClientMessage = 1 << 20;  // a client's control messages are small JSON

json channel_json(std::uint32_t id, const Channel& c) {
  return {{"id", id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name},
          {"schema", c.schema}, {"schemaEncoding", c.schema_encoding}};
}

std::string content_type(const std::string& path) {
  const auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace

class Session;

struct Server::Impl {
  ServerOptions options;
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  std::thread thread;
  std::promise<void> done;
  std::future<void> finished;
  mutable std::mutex mutex;  // channels and subscription counts: read by publishing threads
  std::vector<Channel> channels;
  std::map<std::uint32_t, int> subscribers;  // channel -> subscriptions over all clients
  std::set<std::shared_ptr<Session>> sessions;  // touched on the io thread only
  std::map<std::uint32_t, std::pair<std::uint64_t, std::shared_ptr<const std::string>>> latched;  // io thread only
  std::atomic<std::uint64_t> connections{0}, sent{0}, dropped{0}, protocol_errors{0}, http_requests{0}, clients{0};

  void accept();
  void subscribe_count(std::uint32_t channel, int delta) {
    std::lock_guard<std::mutex> lock(mutex);
    subscribers[channel] += delta;
  }
};

// One TCP connection: an HTTP request, then either a file or a WebSocket session.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Server::Impl& server, tcp::socket socket) : server_(server), http_(std::move(socket)) {}

  void start() {
    http_->expires_after(std::chrono::seconds(30));
    http::async_read(*http_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  // A Message Data frame for this client, if it is subscribed to the channel.
  void deliver(std::uint32_t channel, std::uint64_t timestamp_ns, const std::shared_ptr<const std::string>& payload) {
    const auto it = by_channel_.find(channel);
    if (!open_ || it == by_channel_.end()) return;
    std::string head(13, '\0');
    head[0] = 0x01;
    for (int i = 0; i < 4; ++i) head[1 + i] = static_cast<char>((it->second >> (8 * i)) & 0xff);
    for (int i = 0; i < 8; ++i) head[5 + i] = static_cast<char>((timestamp_ns >> (8 * i)) & 0xff);
    // A slow client: its oldest queued frame of this channel (not the one being written) gives way.
    if (queued_[channel] >= server_.options.queue_per_channel) {
      for (auto q = queue_.begin() + (writing_ ? 1 : 0); q != queue_.end(); ++q)
        if (!q->text && q->channel == channel) {
          queue_.erase(q);
          --queued_[channel];
          ++server_.dropped;
          break;
        }
    }
    queue_.push_back({std::move(head), payload, channel, false});
    ++queued_[channel];
    write_next();
  }

  // Nothing is written before the handshake is over (a write during the
  // accept broke the connection of a client that came while topics appeared).
  void send_text(const json& j) {
    if (!open_) return;
    queue_.push_back({j.dump(), nullptr, 0, true});
    write_next();
  }

  // A channel added after this client's first advertisement; those up to
  // advertised_ it has (channels are numbered in the order they are added).
  void advertise(std::uint32_t id, const json& channel) {
    if (!open_ || id <= advertised_) return;
    advertised_ = id;
    send_text({{"op", "advertise"}, {"channels", json::array({channel})}});
  }

  void close() {
    beast::error_code ec;
    if (ws_) beast::get_lowest_layer(*ws_).socket().close(ec);
    else if (http_) http_->socket().close(ec);
  }

 private:
  struct Out {
    std::string head;  // the text of a text frame, or a binary frame's header
    std::shared_ptr<const std::string> payload;
    std::uint32_t channel;
    bool text;
  };

  void on_request(beast::error_code ec) {
    if (ec) return end();
    if (websocket::is_upgrade(request_)) return upgrade();
    ++server_.http_requests;
    std::string path(request_.target());
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    if (path == "/") path = "/index.html";
    const auto file = server_.options.http_files.find(path);
    auto res = std::make_shared<http::response<http::string_body>>();
    res->version(request_.version());
    res->set(http::field::server, server_.options.name);
    if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
      res->result(http::status::method_not_allowed);
      res->body() = "only GET\n";
    } else if (file == server_.options.http_files.end()) {
      res->result(http::status::not_found);
      res->body() = "no such file: " + path + "\n";
    } else {
      res->result(http::status::ok);
      res->set(http::field::content_type, content_type(path));
      res->set(http::field::cache_control, "no-store");
      res->body() = request_.method() == http::verb::head ? std::string() : file->second;
    }
    res->keep_alive(false);
    res->prepare_payload();
    http::async_write(*http_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->http_->socket().shutdown(tcp::socket::shutdown_send, ignored);
      self->end();
    });
  }

  void upgrade() {
    const std::string offered(request_[http::field::sec_websocket_protocol]);
    if (offered.find(kSubprotocol) == std::string::npos) {
      auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request, request_.version());
      res->body() = std::string("the Foxglove WebSocket protocol: offer the subprotocol ") + kSubprotocol + "\n";
      res->prepare_payload();
      ++server_.protocol_errors;
      return http::async_write(*http_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) { self->end(); });
    }
    http_->expires_never();  // the WebSocket stream keeps time of its own
    ws_.emplace(std::move(*http_));
    http_.reset();
    ws_->set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_->set_option(websocket::stream_base::decorator([name = server_.options.name](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, name);
    }));
    ws_->read_message_max(kMaxClientMessage);
    // A message in one frame, written at once: Beast's default cuts it into
    // frames of 4 kB, a system call each (50 for a camera image) and as many
    // frames for the client to join.
    ws_->auto_fragment(false);
    ws_->async_accept(request_, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) return end();
    ++server_.clients;
    counted_ = true;
    open_ = true;
    send_text({{"op", "serverInfo"}, {"name", server_.options.name}, {"capabilities", json::array()},
               {"supportedEncodings", json::array()}, {"metadata", json::object()},
               {"sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}});
    json all = json::array();
    {
      std::lock_guard<std::mutex> lock(server_.mutex);
      for (std::size_t i = 0; i < server_.channels.size(); ++i) all.push_back(channel_json(static_cast<std::uint32_t>(i + 1), server_.channels[i]));
      advertised_ = static_cast<std::uint32_t>(server_.channels.size());
    }
    if (!all.empty()) send_text({{"op", "advertise"}, {"channels", all}});
    read_next();
  }

  void read_next() {
    ws_->async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->end();
      self->on_message();
      self->read_buffer_.consume(self->read_buffer_.size());
      self->read_next();
    });
  }

  void error(const std::string& what) {
    ++server_.protocol_errors;
    send_text({{"op", "status"}, {"level", 2}, {"message", what}});
  }

  void on_message() {
    if (!ws_->got_text()) return error("binary client messages are not supported (this server offers no clientPublish)");
    json m;
    try {
      m = json::parse(beast::buffers_to_string(read_buffer_.data()));
    } catch (const json::exception& e) {
      return error(std::string("not JSON: ") + e.what());
    }
    try {
      const auto op = m.at("op").get<std::string>();
      if (op == "subscribe") {
        for (const auto& s : m.at("subscriptions")) subscribe(s.at("id").get<std::uint32_t>(), s.at("channelId").get<std::uint32_t>());
      } else if (op == "unsubscribe") {
        for (const auto& id : m.at("subscriptionIds")) unsubscribe(id.get<std::uint32_t>());
      } else {
        error("unsupported op '" + op + "'");
      }
    } catch (const json::exception& e) {
      error(std::string("malformed ") + (m.is_object() && m.contains("op") ? m["op"].dump() : "message") + ": " + e.what());
    }
  }

  void subscribe(std::uint32_t id, std::uint32_t channel) {
    {
      std::lock_guard<std::mutex> lock(server_.mutex);
      if (channel == 0 || channel > server_.channels.size()) return error("subscribe: no channel " + std::to_string(channel));
    }
    if (subscriptions_.count(id)) return error("subscribe: subscription id " + std::to_string(id) + " is in use");
    if (by_channel_.count(channel)) return error("subscribe: channel " + std::to_string(channel) + " is subscribed already");
    subscriptions_[id] = channel;
    by_channel_[channel] = id;
    server_.subscribe_count(channel, 1);
    if (const auto l = server_.latched.find(channel); l != server_.latched.end()) deliver(channel, l->second.first, l->second.second);
  }

  void unsubscribe(std::uint32_t id) {
    const auto it = subscriptions_.find(id);
    if (it == subscriptions_.end()) return error("unsubscribe: no subscription " + std::to_string(id));
    by_channel_.erase(it->second);
    server_.subscribe_count(it->second, -1);
    subscriptions_.erase(it);
  }

  void write_next() {
    if (writing_ || queue_.empty() || !open_) return;
    writing_ = true;
    auto& out = queue_.front();
    ws_->text(out.text);
    const auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) {
      auto& front = self->queue_.front();
      if (!front.text) {
        --self->queued_[front.channel];
        ++self->server_.sent;
      }
      self->queue_.pop_front();
      self->writing_ = false;
      if (ec) return self->end();
      self->write_next();
    };
    if (out.text) ws_->async_write(net::buffer(out.head), done);
    else ws_->async_write(std::array<net::const_buffer, 2>{net::buffer(out.head), net::buffer(*out.payload)}, done);
  }

  // The connection is over: its subscriptions go, and the server lets go of it.
  void end() {
    if (ended_) return;
    ended_ = true;
    open_ = false;
    for (const auto& [id, channel] : subscriptions_) server_.subscribe_count(channel, -1);
    subscriptions_.clear();
    by_channel_.clear();
    if (counted_) --server_.clients;
    close();
    server_.sessions.erase(shared_from_this());
  }

  Server::Impl& server_;
  std::optional<beast::tcp_stream> http_;
  std::optional<websocket::stream<beast::tcp_stream>> ws_;
  beast::flat_buffer buffer_, read_buffer_;
  http::request<http::string_body> request_;
  std::deque<Out> queue_;
  bool writing_ = false, ended_ = false, counted_ = false, open_ = false;
  std::uint32_t advertised_ = 0;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel_;     // channel -> subscription id
  std::map<std::uint32_t, std::size_t> queued_;           // channel -> frames queued
};

void Server::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // the acceptor closed
    ++connections;
    auto s = std::make_shared<Session>(*this, std::move(socket));
    sessions.insert(s);
    s->start();
    accept();
  });
}

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  const auto where = impl_->options.bind + ":" + std::to_string(impl_->options.port);
  try {
    const tcp::endpoint endpoint(net::ip::make_address(impl_->options.bind), static_cast<unsigned short>(impl_->options.port));
    impl_->acceptor.open(endpoint.protocol());
    impl_->acceptor.set_option(net::socket_base::reuse_address(true));
    impl_->acceptor.bind(endpoint);
    impl_->acceptor.listen();
  } catch (const std::exception& e) {
    throw std::runtime_error("foxglove: cannot listen on " + where + ": " + e.what());
  }
  impl_->accept();
  impl_->finished = impl_->done.get_future();
  impl_->thread = std::thread([this] {
    impl_->io.run();
    impl_->done.set_value();
  });
}

// Closing every socket ends every pending operation, so the io thread runs
// out of work and returns; the sockets go before their io_context does.
Server::~Server() {
  net::post(impl_->io, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
    for (const auto& s : std::vector<std::shared_ptr<Session>>(impl_->sessions.begin(), impl_->sessions.end())) s->close();
  });
  if (impl_->finished.wait_for(std::chrono::seconds(5)) != std::future_status::ready) impl_->io.stop();
  impl_->thread.join();
  impl_->sessions.clear();
}

int Server::port() const { return impl_->acceptor.local_endpoint().port(); }

std::uint32_t Server::add_channel(const Channel& channel) {
  std::uint32_t id = 0;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->channels.push_back(channel);
    id = static_cast<std::uint32_t>(impl_->channels.size());
  }
  net::post(impl_->io, [this, id, channel] {
    for (const auto& s : impl_->sessions) s->advertise(id, channel_json(id, channel));
  });
  return id;
}

void Server::publish(std::uint32_t channel, std::uint64_t timestamp_ns, std::shared_ptr<const std::string> payload) {
  bool latched = false;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    latched = channel >= 1 && channel <= impl_->channels.size() && impl_->channels[channel - 1].latched;
  }
  net::post(impl_->io, [this, channel, timestamp_ns, latched, payload = std::move(payload)] {
    if (latched) impl_->latched[channel] = {timestamp_ns, payload};
    for (const auto& s : impl_->sessions) s->deliver(channel, timestamp_ns, payload);
  });
}

bool Server::subscribed(std::uint32_t channel) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto it = impl_->subscribers.find(channel);
  return it != impl_->subscribers.end() && it->second > 0;
}

ServerStats Server::stats() const {
  ServerStats s;
  s.clients = impl_->clients;
  s.connections = impl_->connections;
  s.sent = impl_->sent;
  s.dropped = impl_->dropped;
  s.protocol_errors = impl_->protocol_errors;
  s.http_requests = impl_->http_requests;
  return s;
}

}  // namespace daf::foxglove
