// SimEndpointServer (sim) with SimClient (host), serving the simulated board's requests:
// answers, errors and bad frames.
#include <atomic>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "wire/frame.h"
#include "host/link/framing.h"
#include "host/link/sim_client.h"
#include "host/link/transport.h"
#include "hal/fake/fake_hal.h"
#include "sim/board/simulated_board.h"
#include "sim/link/sim_endpoint_server.h"
#include "tests/sim/test_objects.h"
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

/// The simulated board's handler behind the server (the board does not tick: time stands).
struct BoardHandler {
  hal::fake::FakeByteLink link;
  sim::SimulatedBoard board{link};
  sim::SimRequestHandler handler() {
    return [this](const sim::SimRequest& q) { return board.handle(q); };
  }
};

TEST(LinkSimEndpoint, LoadSceneAndReadGroundTruth) {
  BoardHandler b;
  ServerThread st(b.handler());
  SimClient client(st.server_.url());
  sim::Scene scene = sim::defaultScene();
  scene.set_name("a grid of cubes");
  for (int i = 0; i < 200; ++i) {  // large enough to need several TCP reads
    *scene.add_objects() = sim::testing::restingObject("box" + std::to_string(i), sim::SceneObject::SHAPE_BOX,
                                                      -0.75 + 0.03 * (i % 20), -0.3 + 0.05 * (i / 20), 0.02,
                                                      0.02, 0.02, 0.01);
  }
  client.loadScene(scene);
  auto poses = client.getPoses();
  ASSERT_EQ(poses.size(), 200u);
  EXPECT_EQ(poses[7].name(), "box7");
  EXPECT_NEAR(poses[7].pose().position_m().x(), -0.75 + 0.21, 1e-9);
  EXPECT_NEAR(client.getPose("box199").position_m().y(), 0.15, 1e-9);
  EXPECT_EQ(client.getTime_us(), 0u);
  EXPECT_THAT([&] { client.getPose("cylinder"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("no object named 'cylinder'")));
  // The board's refusal comes back with its message; the world stays.
  scene.mutable_objects(3)->set_mass_kg(0);
  EXPECT_THAT([&] { client.loadScene(scene); }, ::testing::ThrowsMessage<Error>(HasSubstr("mass_kg")));
  // Two clients at once.
  SimClient second(st.server_.url());
  EXPECT_EQ(second.getPoses().size(), 200u);
  EXPECT_EQ(client.getTime_us(), 0u);
}

TEST(LinkSimEndpoint, BadFramesAndRequestsAreCountedAndAnswered) {
  BoardHandler b;
  ServerThread st(b.handler());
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
  EXPECT_EQ(client.getTime_us(), 0u);
  EXPECT_EQ(st.server_.counters().bad_requests, 2u);
}

TEST(LinkSimEndpoint, UrlMustBeTcp) {
  EXPECT_THAT([] { SimClient c("serial:/dev/ttyUSB0"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("TCP only")));
}

}  // namespace
}  // namespace apprentice::link
