#include "sim/link/faulty_byte_link.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/error.h"

namespace apprentice::sim {

LinkFaults parseLinkFaults(const std::string& spec) {
  LinkFaults f;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw Error("--link-faults: '" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), text = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
      throw Error("--link-faults: " + key + "=" + text + " is not a number");
    auto probability = [&](double& out) {
      if (v < 0 || v > 1) throw Error("--link-faults: " + key + " is a probability in [0, 1], got " + text);
      out = v;
    };
    auto time = [&](double& out) {
      if (v < 0) throw Error("--link-faults: " + key + " must be >= 0 s, got " + text);
      out = v;
    };
    if (key == "loss") probability(f.loss);
    else if (key == "flip") probability(f.flip);
    else if (key == "dup") probability(f.duplicate);
    else if (key == "burst") probability(f.burst);
    else if (key == "burst_bytes") {
      if (v < 1 || v > 65536 || v != std::floor(v))
        throw Error("--link-faults: burst_bytes is a whole number in [1, 65536], got " + text);
      f.burst_bytes = int(v);
    } else if (key == "delay_s") time(f.delay_s);
    else if (key == "stall_every_s") time(f.stall_every_s);
    else if (key == "stall_s") time(f.stall_s);
    else if (key == "seed") {
      if (v < 0 || v != std::floor(v)) throw Error("--link-faults: seed is a whole number >= 0, got " + text);
      f.seed = uint64_t(v);
    } else {
      throw Error("--link-faults: unknown key '" + key +
                  "' (loss, flip, dup, burst, burst_bytes, delay_s, stall_every_s, stall_s, seed)");
    }
  }
  if (f.stall_every_s > 0 && f.stall_s >= f.stall_every_s)
    throw Error("--link-faults: stall_s must be shorter than stall_every_s");
  return f;
}

FaultyByteLink::FaultyByteLink(std::unique_ptr<SimByteLink> inner, const LinkFaults& faults,
                               const hal::Clock* clock)
    : inner_(std::move(inner)), f_(faults), clock_(clock), rng_(faults.seed) {}

bool FaultyByteLink::stalled() const {
  if (!(f_.stall_every_s > 0 && f_.stall_s > 0)) return false;
  const uint64_t period = uint64_t(f_.stall_every_s * 1e6), length = uint64_t(f_.stall_s * 1e6);
  const uint64_t t = now();
  // The first stall starts one period after power-up.
  return t >= period && t % period < length;
}

void FaultyByteLink::pass(uint8_t b, std::deque<Pending>& q) {
  ++counters_.bytes;
  if (burst_left_ > 0) {
    --burst_left_;
    ++counters_.lost;
    return;
  }
  if (f_.burst > 0 && u_(rng_) < f_.burst) {
    ++counters_.bursts;
    ++counters_.lost;
    burst_left_ = f_.burst_bytes - 1;
    return;
  }
  if (f_.loss > 0 && u_(rng_) < f_.loss) {
    ++counters_.lost;
    return;
  }
  if (f_.flip > 0 && u_(rng_) < f_.flip) {
    b = uint8_t(b ^ (1u << (rng_() % 8)));
    ++counters_.flipped;
  }
  const uint64_t due = now() + uint64_t(f_.delay_s * 1e6);
  if (q.size() < kMaxQueued) q.push_back({due, b});
  if (f_.duplicate > 0 && u_(rng_) < f_.duplicate && q.size() < kMaxQueued) {
    q.push_back({due, b});
    ++counters_.duplicated;
  }
}

size_t FaultyByteLink::read(uint8_t* buf, size_t max) {
  flushOut();
  if (!stalled()) {
    uint8_t chunk[512];
    const size_t n = inner_->read(chunk, sizeof(chunk));
    for (size_t i = 0; i < n && i < sizeof(chunk); ++i) pass(chunk[i], in_);
  }
  if (stalled()) return 0;
  size_t got = 0;
  const uint64_t t = now();
  while (got < max && !in_.empty() && in_.front().due_us <= t) {
    buf[got++] = in_.front().byte;
    in_.pop_front();
  }
  return got;
}

void FaultyByteLink::flushOut() {
  // What was queued for or from a peer that has gone is not the next peer's.
  if (!inner_->connected()) {
    in_.clear();
    out_.clear();
    burst_left_ = 0;
  }
  const bool s = stalled();
  if (s && !was_stalled_) ++counters_.stalls;
  was_stalled_ = s;
  if (s) return;
  uint8_t chunk[512];
  const uint64_t t = now();
  for (;;) {
    size_t n = 0;
    const size_t room = inner_->writable();
    while (n < sizeof(chunk) && n < room && n < out_.size() && out_[n].due_us <= t) chunk[n] = out_[n].byte, ++n;
    if (n == 0) return;
    const size_t wrote = inner_->write(chunk, n);
    out_.erase(out_.begin(), out_.begin() + long(wrote));
    if (wrote < n) return;
  }
}

size_t FaultyByteLink::writable() const {
  const size_t room = kMaxQueued > out_.size() ? kMaxQueued - out_.size() : 0;
  return inner_->connected() ? room : 0;
}

size_t FaultyByteLink::write(const uint8_t* buf, size_t n) {
  if (!inner_->connected()) return 0;
  const size_t take = n < writable() ? n : writable();
  for (size_t i = 0; i < take; ++i) pass(buf[i], out_);
  flushOut();
  return take;
}

}  // namespace apprentice::sim
