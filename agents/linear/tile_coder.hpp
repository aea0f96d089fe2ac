#pragma once
// Tile coding (Sutton & Barto, "Reinforcement Learning: An Introduction", 2nd
// ed., section 9.5.4): `tilings` overlapping grids of `tiles` cells per input
// dimension over the box [low, high], each shifted by a fraction of a cell.
// An input activates one cell per tiling, so a linear function over the cells
// generalises to nearby inputs while staying cheap. The shifts follow the
// asymmetric displacements (1, 3, 5, ...) / tilings the book recommends, which
// avoid the diagonal artefacts of uniform shifts. Inputs outside the box are
// clamped to it.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace rl {

class TileCoder {
 public:
  TileCoder(Eigen::VectorXd low, Eigen::VectorXd high, int tiles, int tilings);

  int dimensions() const { return static_cast<int>(low_.size()); }
  int tilings() const { return tilings_; }
  int tiles() const { return tiles_; }
  /// Cells over all tilings: tilings x (tiles + 1)^dimensions (a shifted grid
  /// needs one cell more per dimension to cover the box).
  std::int64_t features() const { return features_per_tiling_ * tilings_; }
  /// The active cell of every tiling for `input` (dimensions() values) into
  /// `out` (tilings() entries, each in [0, features())).
  void active(const float* input, std::int64_t* out) const;

 private:
  Eigen::VectorXd low_, scale_;  // scale_: cells per unit of input
  int tiles_, tilings_;
  std::int64_t features_per_tiling_ = 1;
};

}  // namespace rl
