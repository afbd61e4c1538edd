// Geometry of the rolling, robot-centred square grid (odom frame, REP-105).
//
// Cells have global integer coordinates (col, row) = floor(x / res, y / res).
// The window holds side x side of them, starting at origin (col0, row0); a
// global cell lives in storage slot (col mod side, row mod side), so moving
// the window copies nothing: only the slots of cells that enter are cleared
// (the 2-D circular buffer of ANYbotics grid_map). Value type, real-time safe.
#pragma once

#include <cmath>
#include <cstddef>

namespace ramp::core {

class GridWindow {
 public:
  GridWindow() = default;
  GridWindow(int side_cells, double resolution_m) noexcept
      : side_(side_cells), resolution_m_(resolution_m), inv_resolution_(1.0 / resolution_m) {}

  [[nodiscard]] int side() const noexcept { return side_; }
  [[nodiscard]] std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_);
  }
  [[nodiscard]] double resolution_m() const noexcept { return resolution_m_; }
  [[nodiscard]] int origin_col() const noexcept { return col0_; }
  [[nodiscard]] int origin_row() const noexcept { return row0_; }
  void set_origin(int col0, int row0) noexcept {
    col0_ = col0;
    row0_ = row0;
  }

  [[nodiscard]] int col_of(double x_m) const noexcept {
    return static_cast<int>(std::floor(x_m * inv_resolution_));
  }
  [[nodiscard]] int row_of(double y_m) const noexcept { return col_of(y_m); }
  // Odom coordinate of the centre of a global cell.
  [[nodiscard]] double centre_m(int cell) const noexcept {
    return (static_cast<double>(cell) + 0.5) * resolution_m_;
  }
  [[nodiscard]] bool contains(int col, int row) const noexcept {
    return static_cast<unsigned>(col - col0_) < static_cast<unsigned>(side_) &&
           static_cast<unsigned>(row - row0_) < static_cast<unsigned>(side_);
  }
  // Storage slot of any global coordinate (positive modulo).
  [[nodiscard]] int wrap(int cell) const noexcept {
    const int m = cell % side_;
    return m < 0 ? m + side_ : m;
  }
  // Wrap of a slot that is at most one side outside [0, side): no division.
  [[nodiscard]] int wrap_near(int slot) const noexcept {
    return slot < 0 ? slot + side_ : (slot >= side_ ? slot - side_ : slot);
  }
  [[nodiscard]] std::size_t slot_index(int slot_col, int slot_row) const noexcept {
    return static_cast<std::size_t>(slot_row) * static_cast<std::size_t>(side_) +
           static_cast<std::size_t>(slot_col);
  }
  [[nodiscard]] std::size_t index(int col, int row) const noexcept {
    return slot_index(wrap(col), wrap(row));
  }

 private:
  int side_ = 0;
  double resolution_m_ = 1.0;
  double inv_resolution_ = 1.0;
  int col0_ = 0;
  int row0_ = 0;
};

}  // namespace ramp::core
