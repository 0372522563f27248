#include "skillsynth/host/console/web_server.hpp"

#include <civetweb.h>

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace skillsynth::host::console {
namespace {

/// The token from a query string, "" when absent.
std::string tokenOf(const char* query) {
  if (query == nullptr) {
    return {};
  }
  char value[256] = {};
  const int n = mg_get_var(query, std::strlen(query), "token", value, sizeof(value));
  return n > 0 ? std::string(value, static_cast<std::size_t>(n)) : std::string();
}

/// Compares without an early exit, so the time taken says nothing of the token.
bool sameToken(const std::string& a, const std::string& b) {
  unsigned diff = a.size() == b.size() ? 0U : 1U;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    diff |= static_cast<unsigned>(a[i] ^ b[i]);
  }
  return diff == 0;
}

}  // namespace

struct WebServer::Impl {
  WebServerOptions options;
  WebHandlers handlers;
  mg_context* ctx = nullptr;
  mutable std::mutex mutex;
  std::map<std::uint64_t, mg_connection*> connections;
  std::atomic<std::uint64_t> next_client{1};
  std::uint16_t port = 0;

  bool authorised(const mg_request_info* info) const {
    return options.token.empty() || sameToken(tokenOf(info->query_string), options.token);
  }

  static int serveAsset(mg_connection* conn, void* cbdata) {
    auto* self = static_cast<Impl*>(cbdata);
    const mg_request_info* info = mg_get_request_info(conn);
    if (!self->authorised(info)) {
      mg_send_http_error(conn, 403, "%s", "this console needs ?token=...");
      return 403;
    }
    std::string uri = info->local_uri != nullptr ? info->local_uri : "/";
    if (uri == "/index.html") {
      uri = "/";
    }
    std::size_t count = 0;
    const Asset* assets = consoleAssets(count);
    for (std::size_t i = 0; i < count; ++i) {
      if (uri == assets[i].path) {
        mg_send_http_ok(conn, assets[i].mime, static_cast<long long>(assets[i].size));
        mg_write(conn, assets[i].data, assets[i].size);
        return 200;
      }
    }
    mg_send_http_error(conn, 404, "%s", "no such page");
    return 404;
  }
  static int wsConnect(const mg_connection* conn, void* cbdata) {
    auto* self = static_cast<Impl*>(cbdata);
    return self->authorised(mg_get_request_info(conn)) ? 0 : 1;  // non-zero refuses
  }
  static void wsReady(mg_connection* conn, void* cbdata) {
    auto* self = static_cast<Impl*>(cbdata);
    const std::uint64_t id = self->next_client++;
    // CivetWeb's one per-connection slot is a void*: the id is kept in it by
    // value and only ever read back as an integer, never dereferenced.
    // NOLINTNEXTLINE(performance-no-int-to-ptr)
    mg_set_user_connection_data(conn, reinterpret_cast<void*>(static_cast<std::uintptr_t>(id)));
    {
      const std::lock_guard<std::mutex> lock(self->mutex);
      self->connections[id] = conn;
    }
    const std::string hello = self->handlers.on_open ? self->handlers.on_open(id) : std::string();
    if (!hello.empty()) {
      mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, hello.data(), hello.size());
    }
  }
  static int wsData(mg_connection* conn, int bits, char* data, std::size_t len, void* cbdata) {
    auto* self = static_cast<Impl*>(cbdata);
    const int opcode = bits & 0x0F;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) {
      return 0;
    }
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT || !self->handlers.on_message) {
      return 1;
    }
    const auto id = static_cast<std::uint64_t>(
        reinterpret_cast<std::uintptr_t>(mg_get_user_connection_data(conn)));
    const std::string reply = self->handlers.on_message(id, std::string(data, len));
    if (!reply.empty()) {
      mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, reply.data(), reply.size());
    }
    return 1;
  }
  static void wsClose(const mg_connection* conn, void* cbdata) {
    auto* self = static_cast<Impl*>(cbdata);
    const auto id = static_cast<std::uint64_t>(
        reinterpret_cast<std::uintptr_t>(mg_get_user_connection_data(conn)));
    {
      const std::lock_guard<std::mutex> lock(self->mutex);
      self->connections.erase(id);
    }
    if (id != 0 && self->handlers.on_close) {
      self->handlers.on_close(id);
    }
  }
};

WebServer::WebServer(const WebServerOptions& options, WebHandlers handlers)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->handlers = std::move(handlers);
  mg_init_library(MG_FEATURES_WEBSOCKET);
  const std::string listen = options.bind_address + ":" + std::to_string(options.port);
  const char* config[] = {"listening_ports",      listen.c_str(), "num_threads", "16",
                          "websocket_timeout_ms", "3600000",      nullptr};
  mg_callbacks callbacks{};
  mg_init_data init{};
  init.callbacks = &callbacks;
  init.configuration_options = config;
  mg_error_data error{};
  unsigned error_code = 0;
  error.code = &error_code;
  char error_text[256] = {};
  error.text = error_text;
  error.text_buffer_size = sizeof(error_text);
  impl_->ctx = mg_start2(&init, &error);
  if (impl_->ctx == nullptr) {
    throw std::runtime_error("console: cannot listen on " + listen + ": " + error_text);
  }
  mg_server_port ports[4] = {};
  const int n = mg_get_server_ports(impl_->ctx, 4, ports);
  impl_->port = n > 0 ? static_cast<std::uint16_t>(ports[0].port) : options.port;
  mg_set_request_handler(impl_->ctx, "/", &Impl::serveAsset, impl_.get());
  mg_set_websocket_handler(impl_->ctx, "/ws", &Impl::wsConnect, &Impl::wsReady, &Impl::wsData,
                           &Impl::wsClose, impl_.get());
}

WebServer::~WebServer() {
  if (impl_->ctx != nullptr) {
    mg_stop(impl_->ctx);
  }
  mg_exit_library();
}

void WebServer::broadcast(const std::string& text) {
  std::vector<mg_connection*> targets;
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    for (const auto& [id, conn] : impl_->connections) {
      targets.push_back(conn);
    }
    // Writing under the lock: a closing connection is removed (wsClose takes
    // the lock) only after its last write returned.
    for (mg_connection* conn : targets) {
      mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
    }
  }
}

std::size_t WebServer::clients() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->connections.size();
}

std::uint16_t WebServer::port() const noexcept {
  return impl_->port;
}

}  // namespace skillsynth::host::console
