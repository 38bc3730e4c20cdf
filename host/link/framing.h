// Host-side framing on top of firmware/link (the same COBS, CRC-32 and streaming decoder the
// firmware runs, not a second implementation), for libprotobuf messages.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include <google/protobuf/message_lite.h>

namespace apprentice::link {

/// The frame for payload: COBS(payload || CRC-32 LE) || 0x00.
std::string encodeFrame(const std::string& payload);
/// Serializes msg and frames it.
std::string encodeFrame(const google::protobuf::MessageLite& msg);

}  // namespace apprentice::link
