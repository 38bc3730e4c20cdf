#include "host/link/link_client.h"

#include <sys/random.h>

#include <chrono>
#include <cstdio>

#include "wire/frame.h"
#include "common/error.h"
#include "common/link_key.h"
#include "host/link/framing.h"

namespace apprentice::link {
namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point deadlineIn(double s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(s > 0 ? s : 0));
}

std::string hex32(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%08x", v);
  return b;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g s", s);
  return b;
}

}  // namespace

std::string bodyName(const Envelope& env) {
  if (env.body_case() == Envelope::BODY_NOT_SET) return "none";
  const auto* field = Envelope::descriptor()->FindFieldByNumber(int(env.body_case()));
  return field ? field->name() : "body " + std::to_string(int(env.body_case()));
}

LinkClientOptions linkOptionsWithKey(const std::string& key_path) {
  LinkClientOptions o;
  if (!key_path.empty()) o.link_key = readLinkKeyFile(key_path);
  return o;
}

LinkClient::LinkClient(LinkClientOptions options) : opt_(std::move(options)) {
  if (!opt_.link_key.empty() && !keys_.setPsk(opt_.link_key.data(), opt_.link_key.size()))
    throw Error("link key of " + std::to_string(opt_.link_key.size()) + " bytes: a link key has " +
                std::to_string(wire::kLinkKeyMinSize) + " to " + std::to_string(wire::kLinkKeyMaxSize) +
                " bytes");
}

LinkClient::~LinkClient() { close(); }

void LinkClient::connect(const std::string& url) {
  if (transport_ || !url_.empty())
    throw Error("LinkClient::connect(" + url + "): this client already used " + url_ +
                "; make a new LinkClient");
  LinkUrl parsed = parseLinkUrl(url);
  transport_ = openTransport(parsed, opt_.connect_timeout_s);
  {
    std::lock_guard<std::mutex> lock(mu_);
    url_ = transport_->url();
  }
  // A lone delimiter ends whatever partial frame the firmware's decoder may hold.
  const uint8_t zero = 0;
  {
    std::lock_guard<std::mutex> tx(tx_mu_);
    transport_->writeAll(&zero, 1, 1.0);
  }
  reader_ = std::thread([this] { readerLoop(); });
}

Hello LinkClient::open(const std::string& url) {
  connect(url);
  return hello();
}

void LinkClient::close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (transport_) transport_->interrupt();
  if (heartbeat_.joinable()) heartbeat_.join();
  if (reader_.joinable()) reader_.join();
  std::lock_guard<std::mutex> tx(tx_mu_);
  transport_.reset();  // closes the socket or tty
}

bool LinkClient::connected() const {
  std::lock_guard<std::mutex> lock(mu_);
  return !url_.empty() && !failed_ && !stopping_;
}

bool LinkClient::handshaken() const {
  std::lock_guard<std::mutex> lock(mu_);
  return handshaken_;
}

std::string LinkClient::url() const { return url_; }

void LinkClient::fail(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!failed_) {
      failed_ = true;
      error_ = why;
    }
  }
  cv_.notify_all();
}

void LinkClient::throwIfFailed(std::unique_lock<std::mutex>&) const {
  if (failed_) throw Error(error_);
  if (stopping_) throw Error(url_ + ": the link client was closed");
}

uint32_t LinkClient::sendLocked(Envelope& env) {
  if (!transport_) {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) throw Error(url_ + ": the link client was closed");
    throw Error("LinkClient: send before connect()");
  }
  env.set_seq(++tx_seq_);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (failed_) throw Error(error_);
    env.set_ack(peer_seq_);
  }
  const std::string payload = env.SerializeAsString();
  if (payload.size() > wire::kMaxEnvelopeSize)
    throw Error(url_ + ": a " + bodyName(env) + " envelope of " +
                std::to_string(payload.size()) + " bytes is over the firmware's bound of " +
                std::to_string(wire::kMaxEnvelopeSize) + " bytes (see proto/link.options)");
  const std::string frame = encodeFrame(opt_.link_key.empty() ? payload : seal(env, payload));
  transport_->writeAll(reinterpret_cast<const uint8_t*>(frame.data()), frame.size(), 2.0);
  std::lock_guard<std::mutex> lock(mu_);
  ++counters_.tx_frames;
  return env.seq();
}

std::string LinkClient::seal(const Envelope& env, const std::string& payload) {
  std::lock_guard<std::mutex> a(auth_mu_);
  const wire::KeyId id = keys_.hasSession() ? wire::KeyId::kSession : wire::KeyId::kHello;
  if (id == wire::KeyId::kHello && env.body_case() != Envelope::kHello)
    throw Error(url_ + ": no authenticated session for a " + bodyName(env) +
                " envelope: the link's Hello comes first");
  std::string sealed(payload.size() + wire::kAuthOverhead, '\0');
  const size_t n = keys_.seal(id, wire::Direction::kHostToFirmware,
                              reinterpret_cast<const uint8_t*>(payload.data()), payload.size(),
                              reinterpret_cast<uint8_t*>(sealed.data()), sealed.size());
  if (n != sealed.size()) throw Error(url_ + ": cannot seal a " + bodyName(env) + " envelope");
  return sealed;
}

bool LinkClient::openFrame(const uint8_t* p, size_t n, Envelope& env) {
  auto count = [this](uint64_t HostLinkCounters::*c) {
    std::lock_guard<std::mutex> lock(mu_);
    ++(counters_.*c);
    return false;
  };
  auto parse = [&](const uint8_t* e, size_t en) {
    if (env.ParseFromArray(e, int(en))) return true;
    return count(&HostLinkCounters::decode_error);
  };
  if (opt_.link_key.empty()) {
    if (wire::isAuthenticated(p, n)) return count(&HostLinkCounters::auth_unexpected);
    if (n > wire::kMaxEnvelopeSize) return count(&HostLinkCounters::oversize);
    return parse(p, n);
  }
  if (!wire::isAuthenticated(p, n)) {
    // The firmware refuses in plain what it cannot authenticate; nothing else is taken.
    if (n <= wire::kMaxEnvelopeSize && env.ParseFromArray(p, int(n)) && env.has_hello() &&
        !env.hello().accepted())
      return true;
    return count(&HostLinkCounters::auth_missing);
  }
  std::lock_guard<std::mutex> a(auth_mu_);
  const uint8_t* e = nullptr;
  size_t en = 0;
  wire::KeyId id{};
  const wire::AuthResult r = keys_.open(wire::Direction::kFirmwareToHost, p, n, &e, &en, &id);
  if (r == wire::AuthResult::kOk && id == wire::KeyId::kSession) {
    if (!parse(e, en)) return false;
    switch (rx_window_.check(env.seq())) {
      case wire::ReplayWindow::Verdict::kFresh: rx_window_.accept(env.seq()); return true;
      case wire::ReplayWindow::Verdict::kReplayed: return count(&HostLinkCounters::replayed);
      case wire::ReplayWindow::Verdict::kReordered: return count(&HostLinkCounters::reordered);
    }
  }
  // The firmware's Hello that starts a session: its nonce gives the key that must open it.
  if ((r == wire::AuthResult::kNoSession || r == wire::AuthResult::kBadTag) && nonce_drawn_ &&
      p[1] == uint8_t(wire::KeyId::kSession)) {
    Envelope h;
    if (h.ParseFromArray(p + 2, int(n - wire::kAuthOverhead)) && h.has_hello() &&
        h.hello().nonce().size() == wire::kNonceSize) {
      wire::LinkKeys candidate = keys_;
      candidate.startSession(host_nonce_, reinterpret_cast<const uint8_t*>(h.hello().nonce().data()));
      if (candidate.open(wire::Direction::kFirmwareToHost, p, n, &e, &en, &id) == wire::AuthResult::kOk) {
        keys_ = candidate;
        rx_window_.reset();
        rx_window_.accept(h.seq());
        env = std::move(h);
        return true;
      }
    }
  }
  return count(&HostLinkCounters::auth_failed);
}

uint32_t LinkClient::send(Envelope env) {
  std::lock_guard<std::mutex> tx(tx_mu_);
  return sendLocked(env);
}

Hello LinkClient::hello() {
  if (!transport_) throw Error("LinkClient::hello: connect() first");
  Envelope env;
  Hello* h = env.mutable_hello();
  h->set_protocol_version(opt_.protocol_version);
  h->set_schema_hash(opt_.schema_hash);
  h->set_board(opt_.board);
  if (!opt_.link_key.empty()) {
    std::lock_guard<std::mutex> a(auth_mu_);
    if (!nonce_drawn_) {
      size_t done = 0;
      while (done < sizeof(host_nonce_)) {
        const ssize_t got = getrandom(host_nonce_ + done, sizeof(host_nonce_) - done, 0);
        if (got <= 0) throw Error(url_ + ": no random bytes for the link's nonce");
        done += size_t(got);
      }
      nonce_drawn_ = true;
    }
    h->set_nonce(std::string(reinterpret_cast<const char*>(host_nonce_), sizeof(host_nonce_)));
  }
  const auto deadline = deadlineIn(opt_.hello_timeout_s);
  std::unique_lock<std::mutex> lock(mu_);
  peer_hello_.reset();
  while (!peer_hello_) {
    throwIfFailed(lock);
    if (Clock::now() >= deadline)
      throw Error(url_ + ": no Hello from the firmware within " +
                  seconds(opt_.hello_timeout_s) +
                  " (is apprentice-firmware serving this link, and no other host attached?)");
    lock.unlock();
    send(env);
    lock.lock();
    cv_.wait_until(lock, std::min(deadline, deadlineIn(0.5)),
                   [&] { return peer_hello_.has_value() || failed_ || stopping_; });
  }
  const Hello fw = *peer_hello_;
  if (fw.protocol_version() != opt_.protocol_version || fw.schema_hash() != opt_.schema_hash)
    throw Error(url_ + ": firmware '" + fw.board() + "' speaks link protocol " +
                std::to_string(fw.protocol_version()) + " with schema hash " +
                hex32(fw.schema_hash()) + ", this host protocol " +
                std::to_string(opt_.protocol_version) + " with schema hash " +
                hex32(opt_.schema_hash) +
                ": build host and firmware from the same proto/link.proto and link.options");
  if (!fw.accepted())
    throw Error(url_ + ": firmware '" + fw.board() + "' refused the Hello: " +
                (fw.reason().empty() ? std::string("no reason given") : fw.reason()));
  handshaken_ = true;
  lock.unlock();
  if (opt_.heartbeat_period_s > 0 && !heartbeat_.joinable())
    heartbeat_ = std::thread([this] { heartbeatLoop(); });
  return fw;
}

CommandAck LinkClient::command(const Envelope& env_in, double timeout_s) {
  if (env_in.body_case() == Envelope::BODY_NOT_SET)
    throw Error("LinkClient::command: the envelope has no body");
  const auto deadline = deadlineIn(timeout_s);
  uint32_t first = 0;
  for (int attempt = 0;; ++attempt) {
    Envelope env = env_in;
    if (attempt > 0) env.set_retry_of(first);
    {
      std::lock_guard<std::mutex> tx(tx_mu_);
      // Register before sending: the ack may arrive before writeAll returns.
      const uint32_t key = attempt == 0 ? tx_seq_ + 1 : first;
      {
        std::lock_guard<std::mutex> lock(mu_);
        pending_acks_[key];
      }
      try {
        const uint32_t seq = sendLocked(env);
        if (attempt == 0) first = seq;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu_);
        pending_acks_.erase(key);
        throw;
      }
    }
    std::unique_lock<std::mutex> lock(mu_);
    const auto until = opt_.retry_s > 0 ? std::min(deadline, deadlineIn(opt_.retry_s)) : deadline;
    cv_.wait_until(lock, until, [&] { return pending_acks_[first].has_value() || failed_ || stopping_; });
    std::optional<CommandAck> ack = pending_acks_[first];
    if (ack) {
      pending_acks_.erase(first);
      return *ack;
    }
    if (failed_ || stopping_ || Clock::now() >= deadline) {
      pending_acks_.erase(first);
      throwIfFailed(lock);
      throw Error(url_ + ": no CommandAck for " + bodyName(env_in) + " (seq " + std::to_string(first) +
                  ", sent " + std::to_string(attempt + 1) + " times) within " + seconds(timeout_s));
    }
    ++counters_.retries;
  }
}

Status LinkClient::status(double timeout_s) {
  Envelope env;
  env.mutable_status_request();
  const auto deadline = deadlineIn(timeout_s);
  const uint32_t first = send(env);
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    const auto until = opt_.retry_s > 0 ? std::min(deadline, deadlineIn(opt_.retry_s)) : deadline;
    cv_.wait_until(lock, until, [&] { return (status_ && status_ack_ >= first) || failed_ || stopping_; });
    if (status_ && status_ack_ >= first) return *status_;
    throwIfFailed(lock);
    if (Clock::now() >= deadline)
      throw Error(url_ + ": no Status from the firmware within " + seconds(timeout_s) +
                  " of StatusRequest seq " + std::to_string(first));
    ++counters_.retries;
    lock.unlock();
    send(env);  // a read: asking again is harmless
    lock.lock();
  }
}

std::optional<Telemetry> LinkClient::latestTelemetry() const {
  std::lock_guard<std::mutex> lock(mu_);
  return telemetry_;
}
std::optional<Status> LinkClient::latestStatus() const {
  std::lock_guard<std::mutex> lock(mu_);
  return status_;
}
std::optional<GloveSample> LinkClient::latestGlove() const {
  std::lock_guard<std::mutex> lock(mu_);
  return glove_;
}
std::optional<Fault> LinkClient::latestFault() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (faults_.empty()) return std::nullopt;
  return faults_.back();
}
std::vector<Fault> LinkClient::faults() const {
  std::lock_guard<std::mutex> lock(mu_);
  return faults_;
}

Telemetry LinkClient::waitTelemetry(const std::function<bool(const Telemetry&)>& pred,
                                    double timeout_s, const std::string& what,
                                    bool include_recent) {
  const auto deadline = deadlineIn(timeout_s);
  std::unique_lock<std::mutex> lock(mu_);
  uint64_t next = include_recent ? history_end_ - history_.size() : history_end_;
  for (;;) {
    const uint64_t first = history_end_ - history_.size();
    if (next < first) next = first;  // fell behind: the oldest ones are gone
    for (; next < history_end_; ++next) {
      const Telemetry& t = history_[size_t(next - first)];
      if (pred(t)) return t;
    }
    throwIfFailed(lock);
    if (cv_.wait_until(lock, deadline) == std::cv_status::timeout && next == history_end_) {
      std::string last = telemetry_ ? "last telemetry at " +
                                          std::to_string(telemetry_->time_us()) + " us"
                                    : "no telemetry received";
      throw Error(url_ + ": timed out after " + seconds(timeout_s) + " waiting for " + what +
                  " (" + last + ")");
    }
  }
}

int LinkClient::subscribe(std::function<void(const Envelope&)> fn) {
  std::lock_guard<std::mutex> lock(sub_mu_);
  subscribers_[next_subscriber_] = std::move(fn);
  return next_subscriber_++;
}

void LinkClient::unsubscribe(int id) {
  std::lock_guard<std::mutex> lock(sub_mu_);
  subscribers_.erase(id);
}

void LinkClient::startRecording() {
  std::lock_guard<std::mutex> lock(mu_);
  recording_buf_.clear();
  recording_ = true;
}

std::vector<Telemetry> LinkClient::stopRecording() {
  std::lock_guard<std::mutex> lock(mu_);
  recording_ = false;
  return std::move(recording_buf_);
}

HostLinkCounters LinkClient::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counters_;
}

void LinkClient::handle(const Envelope& env) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    // The firmware numbers every frame it tries to send, so a jump in seq is a lost frame.
    if (peer_seq_valid_ && env.seq() > peer_seq_ + 1)
      counters_.seq_gaps += env.seq() - peer_seq_ - 1;
    peer_seq_ = env.seq();
    peer_seq_valid_ = true;
    switch (env.body_case()) {
      case Envelope::kHello: peer_hello_ = env.hello(); break;
      case Envelope::kCommandAck: {
        auto it = pending_acks_.find(env.command_ack().command_seq());
        if (it != pending_acks_.end()) it->second = env.command_ack();
        break;
      }
      case Envelope::kTelemetry:
        ++counters_.telemetry;
        telemetry_ = env.telemetry();
        history_.push_back(env.telemetry());
        ++history_end_;
        while (history_.size() > opt_.telemetry_history) history_.pop_front();
        if (recording_) recording_buf_.push_back(env.telemetry());
        break;
      case Envelope::kStatus:
        status_ = env.status();
        status_ack_ = env.ack();
        ++status_count_;
        break;
      case Envelope::kGlove: glove_ = env.glove(); break;
      case Envelope::kFault: faults_.push_back(env.fault()); break;
      default: break;
    }
  }
  cv_.notify_all();
  std::lock_guard<std::mutex> lock(sub_mu_);
  for (auto& [id, fn] : subscribers_) fn(env);
}

void LinkClient::readerLoop() {
  wire::FrameDecoderN<wire::kMaxLinkPayload> decoder;
  uint8_t buf[4096];
  try {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (stopping_) return;
      }
      const size_t n = transport_->read(buf, sizeof(buf), 0.5);
      for (size_t i = 0; i < n; ++i) {
        const wire::FrameEvent ev = decoder.push(buf[i]);
        if (ev == wire::FrameEvent::kNone) continue;
        if (ev != wire::FrameEvent::kFrame) {
          std::lock_guard<std::mutex> lock(mu_);
          switch (ev) {
            case wire::FrameEvent::kBadCobs: ++counters_.bad_cobs; break;
            case wire::FrameEvent::kBadCrc: ++counters_.bad_crc; break;
            case wire::FrameEvent::kOversize: ++counters_.oversize; break;
            case wire::FrameEvent::kTruncated: ++counters_.truncated; break;
            default: break;
          }
          continue;
        }
        Envelope env;
        if (!openFrame(decoder.payload(), decoder.size(), env)) continue;
        {
          std::lock_guard<std::mutex> lock(mu_);
          if (env.body_case() == Envelope::BODY_NOT_SET) {
            ++counters_.unknown_body;
            continue;
          }
          ++counters_.frames_ok;
        }
        handle(env);
      }
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void LinkClient::heartbeatLoop() {
  Envelope env;
  env.mutable_heartbeat();
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(opt_.heartbeat_period_s));
  auto next = Clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_ && !failed_) {
    lock.unlock();
    try {
      send(env);
    } catch (const std::exception& e) {
      fail(e.what());
      return;
    }
    lock.lock();
    next += period;
    if (next < Clock::now()) next = Clock::now();  // after a stall, do not burst
    cv_.wait_until(lock, next, [&] { return stopping_ || failed_; });
  }
}

}  // namespace apprentice::link
