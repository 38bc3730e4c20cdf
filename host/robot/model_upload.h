// Uploading a learned model to the firmware: 256-byte ModelChunks in order, the CRC-32 of the
// whole image in every chunk, each chunk acknowledged; the firmware checks the image (CRC,
// then decoding and bounds) before it commits it to its flash slot.
#pragma once
#include <cstdint>
#include <string>

#include "host/link/link_client.h"
#include "proto/fixture.pb.h"

namespace apprentice::robot {

/// ModelChunk.kind of a virtual-fixture model (firmware ModelKind::kFixture).
constexpr uint32_t kFixtureModelKind = 1;
/// Largest image the firmware's model slot takes (64 KiB slot less its headers).
constexpr size_t kMaxModelImageBytes = 64 * 1024 - 16 - 4;

/// Sends image as model `kind`; throws apprentice::Error with the firmware's reason when a
/// chunk or the whole image is refused, or when the image is larger than a slot.
void uploadModel(link::LinkClient& link, uint32_t kind, const std::string& image);

/// Serializes and uploads a fixture model.
void uploadFixtureModel(link::LinkClient& link, const fixture::FixtureModel& model);

}  // namespace apprentice::robot
