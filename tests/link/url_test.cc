// Link URL parsing (host) and firmware link specs (sim): accepted forms and clear errors.
#include "host/link/link_url.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "sim/link/open_firmware_link.h"

namespace apprentice::link {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::string& url) {
  try {
    parseLinkUrl(url);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(LinkUrl, ParsesTcp) {
  LinkUrl u = parseLinkUrl("tcp://127.0.0.1:5555");
  EXPECT_EQ(u.kind, LinkUrl::Kind::kTcp);
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 5555);
  EXPECT_EQ(u.str(), "tcp://127.0.0.1:5555");
  EXPECT_EQ(parseLinkUrl("tcp://localhost:1").host, "localhost");
  EXPECT_EQ(parseLinkUrl("tcp://robot-7.lab:65535").port, 65535);
}

TEST(LinkUrl, ParsesSerial) {
  LinkUrl u = parseLinkUrl("serial:/dev/pts/7?baud=115200");
  EXPECT_EQ(u.kind, LinkUrl::Kind::kSerial);
  EXPECT_EQ(u.device, "/dev/pts/7");
  EXPECT_EQ(u.baud, 115200u);
  LinkUrl d = parseLinkUrl("serial:/dev/ttyUSB0");
  EXPECT_EQ(d.baud, kDefaultBaud);
  EXPECT_EQ(d.str(), "serial:/dev/ttyUSB0?baud=115200");
  EXPECT_EQ(parseLinkUrl("serial:/dev/ttyACM1?baud=921600").baud, 921600u);
}

TEST(LinkUrl, RejectsBadUrlsNamingTheFault) {
  EXPECT_THAT(errorOf(""), HasSubstr("expected tcp://HOST:PORT or serial:"));
  EXPECT_THAT(errorOf("http://127.0.0.1:80"), HasSubstr("link URL 'http://127.0.0.1:80'"));
  EXPECT_THAT(errorOf("tcp://127.0.0.1"), HasSubstr("missing :PORT"));
  EXPECT_THAT(errorOf("tcp://:5555"), HasSubstr("missing HOST"));
  EXPECT_THAT(errorOf("tcp://127.0.0.1:0"), HasSubstr("port '0' is not a number in 1..65535"));
  EXPECT_THAT(errorOf("tcp://127.0.0.1:65536"), HasSubstr("port '65536'"));
  EXPECT_THAT(errorOf("tcp://127.0.0.1:55x"), HasSubstr("port '55x'"));
  EXPECT_THAT(errorOf("tcp://127.0.0.1:99999999999999"), HasSubstr("port '99999999999999'"));
  EXPECT_THAT(errorOf("tcp://a b:1"), HasSubstr("host 'a b'"));
  EXPECT_THAT(errorOf("serial:ttyUSB0"), HasSubstr("must be an absolute path"));
  EXPECT_THAT(errorOf("serial:"), HasSubstr("must be an absolute path"));
  EXPECT_THAT(errorOf("serial:/dev/ttyUSB0?baud=12345"), HasSubstr("baud '12345'"));
  EXPECT_THAT(errorOf("serial:/dev/ttyUSB0?baud="), HasSubstr("baud ''"));
  EXPECT_THAT(errorOf("serial:/dev/ttyUSB0?parity=even"), HasSubstr("unknown option 'parity'"));
  EXPECT_THAT(errorOf("serial:pty"), HasSubstr("absolute path"));
}

std::string specError(const std::string& spec) {
  try {
    sim::openFirmwareLink(spec);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(LinkFirmwareSpec, OpensTcpAndPty) {
  auto tcp = sim::openFirmwareLink("tcp://127.0.0.1:0");
  LinkUrl u = parseLinkUrl(tcp->url());  // the URL a host can use
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_GT(u.port, 0);
  auto pty = sim::openFirmwareLink("serial:pty");
  LinkUrl s = parseLinkUrl(pty->url());
  EXPECT_THAT(s.device, HasSubstr("/dev/pts/"));
  EXPECT_EQ(s.baud, 115200u);
}

TEST(LinkFirmwareSpec, RejectsBadSpecs) {
  EXPECT_THAT(specError("udp://127.0.0.1:0"), HasSubstr("expected tcp://HOST:PORT"));
  EXPECT_THAT(specError("tcp://127.0.0.1"), HasSubstr("missing host or port"));
  EXPECT_THAT(specError("tcp://127.0.0.1:70000"), HasSubstr("not 0..65535"));
  EXPECT_THAT(specError("tcp://127.0.0.1:abc"), HasSubstr("not a number"));
  EXPECT_THAT(specError("tcp://no.such.host:0"), HasSubstr("not an IPv4 address"));
  EXPECT_THAT(specError("serial:/dev/ttyUSB0"), HasSubstr("serial:pty"));
  // A port in use is a clear error, not a crash.
  auto first = sim::openFirmwareLink("tcp://127.0.0.1:0");
  const std::string taken = first->url();
  EXPECT_THAT(specError(taken), HasSubstr("cannot listen"));
}

}  // namespace
}  // namespace apprentice::link
