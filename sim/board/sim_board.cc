#include "sim/board/sim_board.h"

namespace apprentice::sim {

SimBoard::SimBoard(SimWorld& world, const SimBoardOptions& o)
    : world_(world),
      clock_(world),
      arm_(world),
      gripper_(world),
      glove_(o.glove_clock ? *o.glove_clock : clock_, o.glove_seed, o.glove_noise_m),
      store_(o.nv_store_path, o.nv_store_size, o.nv_sector_size) {}

hal::Hal SimBoard::hal(hal::ByteLink& link) {
  return hal::Hal{clock_, arm_, gripper_, glove_, link, store_, kBoardName};
}

}  // namespace apprentice::sim
