// The sim's ByteLinks against the host's transports: TCP loopback (with reconnects) and a
// pty opened by the host's serial transport through its slave path; LinkEndpoint across a
// reconnect.
#include <cstring>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pb_encode.h>

#include "firmware/link/endpoint.h"
#include "common/error.h"
#include "host/link/framing.h"
#include "host/link/transport.h"
#include "proto/link.pb.h"
#include "sim/link/pty_byte_link.h"
#include "sim/link/tcp_server_byte_link.h"
#include "tests/link/test_util.h"

namespace apprentice::link {
namespace {

using testing::waitFor;

std::string readFromLink(hal::ByteLink& l, size_t want) {
  std::string got;
  waitFor([&] {
    uint8_t buf[512];
    size_t n = l.read(buf, sizeof(buf));
    got.append(reinterpret_cast<char*>(buf), n);
    return got.size() >= want;
  });
  return got;
}

std::string readFromTransport(Transport& t, size_t want) {
  std::string got;
  waitFor([&] {
    uint8_t buf[512];
    size_t n = t.read(buf, sizeof(buf), 0.05);
    got.append(reinterpret_cast<char*>(buf), n);
    return got.size() >= want;
  });
  return got;
}

void writeAll(hal::ByteLink& l, const std::string& s) {
  ASSERT_GE(l.writable(), s.size());
  ASSERT_EQ(l.write(reinterpret_cast<const uint8_t*>(s.data()), s.size()), s.size());
}

TEST(LinkTransport, TcpLoopbackBothWays) {
  sim::TcpServerByteLink server;  // 127.0.0.1, free port
  EXPECT_FALSE(server.connected());
  EXPECT_EQ(server.writable(), 0u) << "nothing may be queued without a peer";
  auto host = openTcp(parseLinkUrl(server.url()), 5.0);
  EXPECT_TRUE(waitFor([&] {
    uint8_t b;
    server.read(&b, 0);
    return server.connected();
  }));
  const std::string to_fw = std::string("hello\0firmware", 14);
  host->writeAll(reinterpret_cast<const uint8_t*>(to_fw.data()), to_fw.size(), 2.0);
  EXPECT_EQ(readFromLink(server, to_fw.size()), to_fw);
  std::string to_host(100000, '\0');
  for (size_t i = 0; i < to_host.size(); ++i) to_host[i] = char(i * 31);
  writeAll(server, to_host);
  EXPECT_EQ(readFromTransport(*host, to_host.size()), to_host);
}

TEST(LinkTransport, TcpServerAcceptsTheNextHostAfterADisconnect) {
  sim::TcpServerByteLink server;
  for (int round = 0; round < 3; ++round) {
    auto host = openTcp(parseLinkUrl(server.url()), 5.0);
    const std::string msg = "round " + std::to_string(round);
    host->writeAll(reinterpret_cast<const uint8_t*>(msg.data()), msg.size(), 2.0);
    EXPECT_EQ(readFromLink(server, msg.size()), msg);
    EXPECT_TRUE(server.connected());
    writeAll(server, "ack");
    EXPECT_EQ(readFromTransport(*host, 3), "ack");
    host.reset();  // disconnect
    EXPECT_TRUE(waitFor([&] {
      uint8_t b[16];
      server.read(b, sizeof(b));
      return !server.connected();
    }));
  }
}

TEST(LinkTransport, TcpHostReportsClosedLink) {
  auto server = std::make_unique<sim::TcpServerByteLink>();
  auto host = openTcp(parseLinkUrl(server->url()), 5.0);
  waitFor([&] {
    uint8_t b;
    server->read(&b, 0);
    return server->connected();
  });
  server.reset();
  EXPECT_THROW(
      {
        for (int i = 0; i < 1000; ++i) {
          uint8_t b[16];
          host->read(b, sizeof(b), 0.05);
        }
      },
      Error);
}

TEST(LinkTransport, TcpConnectRefusedIsAClearError) {
  uint16_t port;
  { sim::TcpServerByteLink gone; port = gone.port(); }
  try {
    openTcp(parseLinkUrl("tcp://127.0.0.1:" + std::to_string(port)), 2.0);
    FAIL() << "connect should fail";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot connect"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(std::to_string(port)));
  }
}

TEST(LinkTransport, PtyRoundTripThroughTheSerialTransport) {
  sim::PtyByteLink pty;
  LinkUrl url = parseLinkUrl(pty.url());
  ASSERT_EQ(url.device, pty.slavePath());
  auto host = openSerial(url);
  // Every byte value must pass unchanged (raw mode: no CR/LF mapping, no echo, no ^C).
  std::string all;
  for (int i = 0; i < 256; ++i) all.push_back(char(i));
  for (int rep = 0; rep < 8; ++rep) all += all.substr(0, 256);
  host->writeAll(reinterpret_cast<const uint8_t*>(all.data()), all.size(), 2.0);
  EXPECT_EQ(readFromLink(pty, all.size()), all);
  writeAll(pty, all);
  EXPECT_EQ(readFromTransport(*host, all.size()), all);
  EXPECT_TRUE(pty.connected());
  // The host closes the slave: the sim sees it; a new host can open it again.
  host.reset();
  EXPECT_TRUE(waitFor([&] {
    uint8_t b[16];
    pty.read(b, sizeof(b));
    return !pty.connected();
  }));
  EXPECT_EQ(pty.writable(), 0u);
  host = openSerial(url);
  EXPECT_TRUE(waitFor([&] {
    uint8_t b[16];
    pty.read(b, sizeof(b));
    return pty.connected();
  }));
  writeAll(pty, "again");
  EXPECT_EQ(readFromTransport(*host, 5), "again");
}

TEST(LinkTransport, SerialRejectsNonTtyAndMissingDevice) {
  EXPECT_THAT([] { openSerial(parseLinkUrl("serial:/dev/null")); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("not a serial line")));
  EXPECT_THAT([] { openSerial(parseLinkUrl("serial:/dev/does-not-exist?baud=9600")); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("cannot open")));
}

/// Forwards to another ByteLink and counts the bytes read through it.
class CountingLink final : public hal::ByteLink {
 public:
  explicit CountingLink(hal::ByteLink& inner) : inner_(inner) {}
  size_t read(uint8_t* buf, size_t max) override {
    size_t n = inner_.read(buf, max);
    bytes_read += n;
    return n;
  }
  size_t writable() const override { return inner_.writable(); }
  size_t write(const uint8_t* buf, size_t n) override { return inner_.write(buf, n); }
  bool connected() const override { return inner_.connected(); }
  size_t bytes_read = 0;

 private:
  hal::ByteLink& inner_;
};

// A host that dies in the middle of a frame must not spoil the next host's first frame.
TEST(LinkTransport, EndpointForgetsAPartialFrameWhenTheHostReconnects) {
  sim::TcpServerByteLink server;
  CountingLink counting(server);
  fw::LinkEndpoint ep(counting);
  apprentice_link_Envelope in;
  Envelope hb;
  hb.set_seq(77);
  hb.mutable_heartbeat();
  const std::string frame = encodeFrame(hb);
  {
    auto host = openTcp(parseLinkUrl(server.url()), 5.0);
    host->writeAll(reinterpret_cast<const uint8_t*>(frame.data()), frame.size() / 2, 2.0);
    // The firmware consumes the half frame before the host goes away.
    ASSERT_TRUE(waitFor([&] {
      EXPECT_FALSE(ep.poll(in));
      return counting.bytes_read == frame.size() / 2;
    }));
    EXPECT_EQ(ep.connections(), 1u);
  }
  waitFor([&] {
    ep.poll(in);
    return !server.connected();
  });
  auto host2 = openTcp(parseLinkUrl(server.url()), 5.0);
  host2->writeAll(reinterpret_cast<const uint8_t*>(frame.data()), frame.size(), 2.0);
  bool got = waitFor([&] { return ep.poll(in); });
  ASSERT_TRUE(got);
  EXPECT_EQ(in.seq, 77u);
  EXPECT_EQ(ep.connections(), 2u);
  EXPECT_EQ(ep.counters().bad_cobs + ep.counters().bad_crc, 0u);
}

}  // namespace
}  // namespace apprentice::link
