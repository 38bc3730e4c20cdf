// Learned models uploaded in checked chunks (DESIGN.md "The link"): ModelChunk messages are
// written into the model's two-slot store as they arrive, the whole image is checked by its
// CRC-32 and by decoding it before it is committed, and a committed fixture model is what
// the virtual fixture runs, also after a power cycle.
#pragma once
#include <stdint.h>

#include "firmware/core/command_result.h"
#include "firmware/core/dual_slot_store.h"
#include "firmware/core/virtual_fixture.h"
#include "hal/nv_store.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

/// What a ModelChunk upload carries (ModelChunk.kind).
enum class ModelKind : uint32_t {
  kFixture = 1,  ///< apprentice.fixture.FixtureModel (virtual fixtures, thesis ch. 2)
};

class ModelUpload {
 public:
  /// The model store: two slots of slot_bytes from offset in nv. A fixture model loads into
  /// fixture, checked against fixture_schema_hash.
  ModelUpload(hal::NvStore& nv, size_t offset, size_t slot_bytes, VirtualFixture& fixture,
              uint32_t fixture_schema_hash);
  /// Loads the model uploaded before power-up, if any; true when one was loaded.
  bool loadStored() { return loadFixture(false); }
  /// One chunk of an upload: offset 0 starts one, the last completes it.
  CommandResult onChunk(const apprentice_link_ModelChunk& c);
  /// Generation counter of the stored model (0 before the first).
  uint32_t generation() { return store_.find() >= 0 ? store_.generation() : 0; }

 private:
  bool loadFixture(bool pending);

  DualSlotStore store_;
  VirtualFixture& fixture_;
  uint32_t fixture_schema_hash_;
  bool uploading_ = false;
  uint32_t kind_ = 0, total_ = 0, next_ = 0, crc_ = 0;
  uint32_t running_crc_ = 0, payload_crc_ = 0;
};

}  // namespace apprentice::fw
