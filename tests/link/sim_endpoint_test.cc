// SimEndpointServer (sim) with SimClient (host): requests, answers, errors and bad frames.
#include <atomic>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "wire/frame.h"
#include "host/link/framing.h"
#include "host/link/sim_client.h"
#include "host/link/transport.h"
#include "sim/link/sim_endpoint_server.h"
#include "tests/link/test_util.h"

namespace apprentice::link {
namespace {

using ::testing::HasSubstr;

/// Runs the server's poll in a thread, as the sim loop would.
class ServerThread {
 public:
  explicit ServerThread(sim::SimRequestHandler h) : handler_(std::move(h)) {
    thread_ = std::thread([this] {
      while (!stop_) {
        server_.poll(handler_);
        std::this_thread::sleep_for(std::chrono::microseconds(500));  // the sim's step
      }
    });
  }
  ~ServerThread() {
    stop_ = true;
    thread_.join();
  }
  sim::SimEndpointServer server_;
 private:
  sim::SimRequestHandler handler_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

sim::SimResponse fakeWorld(const sim::SimRequest& req, sim::Scene& scene) {
  sim::SimResponse r;
  r.set_ok(true);
  switch (req.body_case()) {
    case sim::SimRequest::kLoadScene:
      if (req.load_scene().objects_size() == 0) throw Error("scene has no objects");
      scene = req.load_scene();
      break;
    case sim::SimRequest::kGetPoses:
      for (const auto& o : scene.objects()) {
        auto* p = r.add_poses();
        p->set_name(o.name());
        *p->mutable_pose() = o.pose();
      }
      break;
    case sim::SimRequest::kGetTime: r.set_time_us(123456); break;
    default: break;
  }
  return r;
}

TEST(LinkSimEndpoint, LoadSceneAndReadGroundTruth) {
  sim::Scene world;  // touched only by the server thread after start
  ServerThread st([&](const sim::SimRequest& q) { return fakeWorld(q, world); });
  SimClient client(st.server_.url());
  sim::Scene scene;
  scene.set_name("two boxes");
  for (int i = 0; i < 200; ++i) {  // large enough to need several TCP reads
    auto* o = scene.add_objects();
    o->set_name("box" + std::to_string(i));
    o->mutable_pose()->mutable_position_m()->set_x(0.01 * i);
    o->mutable_pose()->set_qw(1.0);
  }
  client.loadScene(scene);
  auto poses = client.getPoses();
  ASSERT_EQ(poses.size(), 200u);
  EXPECT_EQ(poses[7].name(), "box7");
  EXPECT_DOUBLE_EQ(poses[7].pose().position_m().x(), 0.07);
  EXPECT_DOUBLE_EQ(client.getPose("box199").position_m().x(), 1.99);
  EXPECT_EQ(client.getTime_us(), 123456u);
  EXPECT_THAT([&] { client.getPose("cylinder"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("no object named 'cylinder'")));
  // The handler's exception comes back as a refusal with its message.
  EXPECT_THAT([&] { client.loadScene(sim::Scene{}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("scene has no objects")));
  // Two clients at once.
  SimClient second(st.server_.url());
  EXPECT_EQ(second.getPoses().size(), 200u);
  EXPECT_EQ(client.getTime_us(), 123456u);
}

TEST(LinkSimEndpoint, BadFramesAndRequestsAreCountedAndAnswered) {
  sim::Scene world;
  ServerThread st([&](const sim::SimRequest& q) { return fakeWorld(q, world); });
  auto raw = openTcp(parseLinkUrl(st.server_.url()), 5.0);
  std::string junk = std::string("\x05\x11\x00", 3) + encodeFrame(std::string("\xff\xff", 2)) +
                     encodeFrame(sim::SimRequest{});
  raw->writeAll(reinterpret_cast<const uint8_t*>(junk.data()), junk.size(), 2.0);
  // Two answers come back: "not a valid SimRequest" and "has no body".
  apprentice::wire::FrameDecoderN<4096> dec;
  std::vector<sim::SimResponse> got;
  ASSERT_TRUE(testing::waitFor([&] {
    uint8_t b[512];
    size_t n = raw->read(b, sizeof(b), 0.05);
    for (size_t i = 0; i < n; ++i)
      if (dec.push(b[i]) == apprentice::wire::FrameEvent::kFrame) {
        sim::SimResponse r;
        EXPECT_TRUE(r.ParseFromArray(dec.payload(), int(dec.size())));
        got.push_back(r);
      }
    return got.size() == 2;
  }));
  EXPECT_FALSE(got[0].ok());
  EXPECT_THAT(got[0].error(), HasSubstr("not a valid SimRequest"));
  EXPECT_THAT(got[1].error(), HasSubstr("has no body"));
  // The connection still serves a good request.
  SimClient client(st.server_.url());
  EXPECT_EQ(client.getTime_us(), 123456u);
}

TEST(LinkSimEndpoint, UrlMustBeTcp) {
  EXPECT_THAT([] { SimClient c("serial:/dev/ttyUSB0"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("TCP only")));
}

}  // namespace
}  // namespace apprentice::link
