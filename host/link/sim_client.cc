#include "host/link/sim_client.h"

#include <chrono>

#include "wire/frame.h"
#include "common/error.h"
#include "host/link/framing.h"
#include "host/link/link_url.h"

namespace apprentice::link {

struct SimClient::Decoder {
  wire::FrameDecoderN<wire::kMaxSimMessageSize> frames;
};

SimClient::SimClient(const std::string& url, double timeout_s)
    : decoder_(std::make_unique<Decoder>()) {
  LinkUrl parsed = parseLinkUrl(url);
  if (parsed.kind != LinkUrl::Kind::kTcp)
    throw Error("sim endpoint URL '" + url + "': the sim endpoint is TCP only (tcp://HOST:PORT)");
  transport_ = openTcp(parsed, timeout_s);
}

SimClient::~SimClient() = default;

sim::SimResponse SimClient::request(sim::SimRequest req, double timeout_s) {
  req.set_id(next_id_++);
  const std::string frame = encodeFrame(req);
  transport_->writeAll(reinterpret_cast<const uint8_t*>(frame.data()), frame.size(), timeout_s);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  uint8_t buf[4096];
  for (;;) {
    const double left_s = std::chrono::duration<double>(deadline -
                                                        std::chrono::steady_clock::now())
                              .count();
    if (left_s <= 0)
      throw Error(url() + ": no answer from the simulator to request " +
                  std::to_string(req.id()) + " within " + std::to_string(timeout_s) + " s");
    const size_t n = transport_->read(buf, sizeof(buf), left_s);
    for (size_t i = 0; i < n; ++i) {
      if (decoder_->frames.push(buf[i]) != wire::FrameEvent::kFrame) continue;
      sim::SimResponse resp;
      if (!resp.ParseFromArray(decoder_->frames.payload(), int(decoder_->frames.size())))
        continue;
      if (resp.id() != req.id()) continue;  // a late answer to an earlier, timed-out request
      if (!resp.ok())
        throw Error(url() + ": the simulator refused the request: " +
                    (resp.error().empty() ? std::string("no reason given") : resp.error()));
      return resp;
    }
  }
}

void SimClient::loadScene(const sim::Scene& scene, double timeout_s) {
  sim::SimRequest req;
  *req.mutable_load_scene() = scene;
  request(req, timeout_s);
}

std::vector<sim::ObjectPose> SimClient::getPoses(double timeout_s) {
  sim::SimRequest req;
  req.set_get_poses(true);
  sim::SimResponse resp = request(req, timeout_s);
  return {resp.poses().begin(), resp.poses().end()};
}

sim::Pose3 SimClient::getPose(const std::string& name, double timeout_s) {
  for (const auto& p : getPoses(timeout_s))
    if (p.name() == name) return p.pose();
  throw Error(url() + ": the simulated scene has no object named '" + name + "'");
}

uint64_t SimClient::getTime_us(double timeout_s) {
  sim::SimRequest req;
  req.set_get_time(true);
  return request(req, timeout_s).time_us();
}

}  // namespace apprentice::link
