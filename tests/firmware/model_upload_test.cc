// Model upload on its own, on the fake flash: chunks in sequence or refused, the image checked
// by its CRC and by decoding before it is committed, and the committed model loaded again
// after a power cycle.
#include "firmware/core/model_upload.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "firmware/core/firmware.h"
#include "hal/fake/fake_hal.h"
#include "tests/firmware/fixture_models.h"
#include "wire/crc32.h"

namespace apprentice::fw {
namespace {

struct UploadTest : ::testing::Test {
  hal::fake::FakeNvStore nv;
  VirtualFixture fixture;
  ModelUpload upload{nv, StoreLayout::kModelOffset, StoreLayout::kModelSlot, fixture, proto::kFixtureSchemaHash};

  apprentice_link_ModelChunk chunk(const std::vector<uint8_t>& image, size_t offset, size_t n, uint32_t crc) {
    apprentice_link_ModelChunk c = apprentice_link_ModelChunk_init_zero;
    c.kind = static_cast<uint32_t>(ModelKind::kFixture);
    c.total_size = static_cast<uint32_t>(image.size());
    c.total_crc32 = crc;
    c.offset = static_cast<uint32_t>(offset);
    c.data.size = static_cast<pb_size_t>(n);
    std::memcpy(c.data.bytes, image.data() + offset, n);
    return c;
  }
  CommandResult send(const std::vector<uint8_t>& image, uint32_t crc) {
    CommandResult r = accepted();
    for (size_t off = 0; off < image.size() && r.result == apprentice_link_Result_RESULT_OK; off += 256)
      r = upload.onChunk(chunk(image, off, std::min<size_t>(256, image.size() - off), crc));
    return r;
  }
};

TEST_F(UploadTest, AGoodImageIsStoredAndSurvivesAPowerCycle) {
  EXPECT_FALSE(upload.loadStored());
  EXPECT_EQ(upload.generation(), 0u);
  const auto image =
      testing::encodeModel(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{-1, 0, 0}}}));
  ASSERT_GT(image.size(), 256u);  // more than one chunk
  const CommandResult r = send(image, wire::crc32(image.data(), image.size()));
  EXPECT_EQ(r.result, apprentice_link_Result_RESULT_OK) << r.detail;
  EXPECT_STREQ(r.detail, "model stored");
  EXPECT_EQ(upload.generation(), 1u);
  EXPECT_EQ(fixture.states(), 4);
  VirtualFixture after_reboot;
  ModelUpload again(nv, StoreLayout::kModelOffset, StoreLayout::kModelSlot, after_reboot, proto::kFixtureSchemaHash);
  EXPECT_TRUE(again.loadStored());
  EXPECT_EQ(after_reboot.states(), 4);
}

TEST_F(UploadTest, ChunksOutOfSequenceAndBadImagesAreRefused) {
  const auto image = testing::encodeModel(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}));
  const uint32_t crc = wire::crc32(image.data(), image.size());
  ASSERT_EQ(upload.onChunk(chunk(image, 0, 256, crc)).result, apprentice_link_Result_RESULT_OK);
  const CommandResult skipped = upload.onChunk(chunk(image, 512, 256, crc));
  EXPECT_EQ(skipped.result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_NE(std::strstr(skipped.detail, "out of sequence"), nullptr);
  // A chunk that does not continue an upload is refused too, until one starts at offset 0.
  EXPECT_EQ(upload.onChunk(chunk(image, 256, 256, crc)).result, apprentice_link_Result_RESULT_INVALID);
  auto corrupt = image;
  corrupt[100] ^= 0x01;
  const CommandResult bad_crc = send(corrupt, crc);
  EXPECT_EQ(bad_crc.result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_NE(std::strstr(bad_crc.detail, "CRC"), nullptr);
  std::vector<uint8_t> junk(600, 0x5A);
  EXPECT_EQ(send(junk, wire::crc32(junk.data(), junk.size())).result, apprentice_link_Result_RESULT_INVALID);
  apprentice_link_ModelChunk c = chunk(image, 0, 256, crc);
  c.kind = 2;
  EXPECT_EQ(upload.onChunk(c).result, apprentice_link_Result_RESULT_INVALID);
  c = chunk(image, 0, 256, crc);
  c.total_size = StoreLayout::kModelSlot;
  EXPECT_EQ(upload.onChunk(c).result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(upload.generation(), 0u);  // nothing refused was stored
  EXPECT_FALSE(fixture.loaded());
}

}  // namespace
}  // namespace apprentice::fw
