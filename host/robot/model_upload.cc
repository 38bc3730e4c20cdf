#include "host/robot/model_upload.h"

#include "wire/crc32.h"
#include "common/error.h"
#include "host/robot/robot.h"

namespace apprentice::robot {

void uploadModel(link::LinkClient& link, uint32_t kind, const std::string& image) {
  if (image.empty()) throw Error("model upload: the image is empty");
  if (image.size() > kMaxModelImageBytes)
    throw Error("model upload: the image is " + std::to_string(image.size()) +
                " bytes, the firmware's model slot holds " + std::to_string(kMaxModelImageBytes));
  const auto* bytes = reinterpret_cast<const uint8_t*>(image.data());
  const uint32_t crc = wire::crc32(bytes, image.size());
  constexpr size_t kChunk = 256;
  for (size_t off = 0; off < image.size(); off += kChunk) {
    link::Envelope env;
    auto* c = env.mutable_model_chunk();
    c->set_kind(kind);
    c->set_total_size(static_cast<uint32_t>(image.size()));
    c->set_total_crc32(crc);
    c->set_offset(static_cast<uint32_t>(off));
    c->set_data(image.substr(off, kChunk));
    const link::CommandAck ack = link.command(env, 5.0);
    if (ack.result() != link::RESULT_OK)
      throw Error("model upload refused by the firmware at byte " + std::to_string(off) + ": " +
                  resultName(ack.result()) + " (" + ack.detail() + ")");
  }
}

void uploadFixtureModel(link::LinkClient& link, const fixture::FixtureModel& model) {
  std::string image;
  if (!model.SerializeToString(&image)) throw Error("fixture model: cannot serialize");
  uploadModel(link, kFixtureModelKind, image);
}

}  // namespace apprentice::robot
