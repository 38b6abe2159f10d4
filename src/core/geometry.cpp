// SPDX-License-Identifier: Apache-2.0
#include "sdh/geometry.hpp"

namespace sdh {

PadLayout::Columns PadLayout::texel_columns(int row) const {
  if (row < 0 || row >= rows) return {};
  const int rows_from_tip = row0_at_tip ? row : rows - 1 - row;
  if (rows_from_tip >= narrow_rows) return {0, cols};
  const int first_narrow_col = (cols - narrow_cols) / 2;
  return {first_narrow_col, first_narrow_col + narrow_cols};
}

bool PadLayout::has_texel(int row, int col) const {
  const Columns existing = texel_columns(row);
  return col >= existing.first && col < existing.end;
}

double PadLayout::row_center_mm(int row) const {
  const int rows_from_joint = row0_at_tip ? rows - 1 - row : row;
  return (rows_from_joint + 0.5) * pitch_mm;
}

}  // namespace sdh
