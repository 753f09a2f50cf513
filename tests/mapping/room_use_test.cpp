// Room use from the objects in a room: known furnishings give their use; kinds decide corridors and stairwells.
#include <gtest/gtest.h>

#include <numeric>

#include "strata/mapping/room_use.h"

namespace strata {

TEST(RoomUse, TypicalFurnishingsGiveTheirUse) {
  EXPECT_EQ(likeliestUse(inferRoomUse(RoomKind::Room, 14, {"bed", "cabinet", "chair"})), RoomUse::Bedroom);
  EXPECT_EQ(likeliestUse(inferRoomUse(RoomKind::Room, 20, {"table", "chair", "chair", "chair", "chair", "plant"})),
            RoomUse::Meeting);
  EXPECT_EQ(likeliestUse(inferRoomUse(RoomKind::Room, 12, {"table", "monitor", "chair", "cabinet", "plant"})),
            RoomUse::Office);
  EXPECT_EQ(likeliestUse(inferRoomUse(RoomKind::Room, 18, {"sofa", "table", "plant", "cabinet"})), RoomUse::Lounge);
  EXPECT_EQ(likeliestUse(inferRoomUse(RoomKind::Room, 3, {"cabinet", "cabinet"})), RoomUse::Storage);
  const RoomUseProbabilities p = inferRoomUse(RoomKind::Room, 14, {"bed", "chair"});
  EXPECT_NEAR(std::accumulate(p.begin(), p.end(), 0.0), 1.0, 1e-12);
  EXPECT_GT(p[static_cast<std::size_t>(RoomUse::Bedroom)], 0.85);
}

TEST(RoomUse, KindsDecideCorridorsAndStairwellsAndUnknownClassesSayNothing) {
  EXPECT_EQ(inferRoomUse(RoomKind::Corridor, 40, {"plant"})[static_cast<std::size_t>(RoomUse::Corridor)], 1.0);
  EXPECT_EQ(inferRoomUse(RoomKind::Stairwell, 20, {})[static_cast<std::size_t>(RoomUse::Stairwell)], 1.0);
  EXPECT_EQ(inferRoomUse(RoomKind::Room, 20, {"unicorn"}), inferRoomUse(RoomKind::Room, 20, {}));
  const RoomUseProbabilities empty = inferRoomUse(RoomKind::Room, 20, {});
  EXPECT_EQ(empty[static_cast<std::size_t>(RoomUse::Corridor)], 0.0);
  EXPECT_NEAR(empty[static_cast<std::size_t>(RoomUse::Office)], empty[static_cast<std::size_t>(RoomUse::Bedroom)],
              1e-12);
}

}  // namespace strata
