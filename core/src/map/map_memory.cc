// Persistent memory (section II): aggregate the raw maps of the last
// memory_window_s (occupied wins), then every cell the aggregate leaves unknown
// keeps what the previous final map said. A cell's last free and last occupied
// update numbers are the whole history this needs.
#include "ramp/core/map/rolling_terrain_map.hpp"

namespace ramp::core {

namespace {

// Restrict-qualified so it vectorises (a byte pointer may alias anything).
void apply_rule(const std::uint32_t* __restrict free_seq, const std::uint32_t* __restrict occ_seq,
                std::uint8_t* __restrict state, std::size_t begin, std::size_t end,
                std::uint32_t first) noexcept {
  constexpr auto kFree = static_cast<std::uint8_t>(CellState::kFree);
  constexpr auto kOcc = static_cast<std::uint8_t>(CellState::kOccupied);
  for (std::size_t i = begin; i < end; ++i) {
    std::uint8_t s = state[i];
    s = free_seq[i] >= first ? kFree : s;
    s = occ_seq[i] >= first ? kOcc : s;
    state[i] = s;
  }
}

}  // namespace

void RollingTerrainMap::apply_memory() noexcept {
  const std::uint32_t first = window_first_seq_;
  const std::uint32_t* free_seq = free_seq_.data();
  const std::uint32_t* occ_seq = occ_seq_.data();
  auto* state = reinterpret_cast<std::uint8_t*>(state_.data());
  parallel_range(state_.size(), 65536, [&](std::size_t begin, std::size_t end) {
    apply_rule(free_seq, occ_seq, state, begin, end, first);
  });
}

}  // namespace ramp::core
