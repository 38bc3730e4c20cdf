#include "host/link/framing.h"

#include "wire/frame.h"
#include "common/error.h"

namespace apprentice::link {

std::string encodeFrame(const std::string& payload) {
  std::string frame(wire::maxFrameSizeFor(payload.size()), '\0');
  const size_t n = wire::encodeFrame(reinterpret_cast<const uint8_t*>(payload.data()),
                                   payload.size(), reinterpret_cast<uint8_t*>(frame.data()),
                                   frame.size());
  if (n == 0) throw Error("encodeFrame: internal error, frame bound too small");
  frame.resize(n);
  return frame;
}

std::string encodeFrame(const google::protobuf::MessageLite& msg) {
  return encodeFrame(msg.SerializeAsString());
}

}  // namespace apprentice::link
