// Percolation diagnostic: does the set S = {valid cells with P >= sigma_n} hold a band that
// separates the bottom of the layer from its top?
//
// Definition used (2D and 3D alike): S percolates when no path of cells outside S (P < sigma_n
// or masked) joins the bottom row (k = 0) to the top row (k = Nz - 1), moving between face
// neighbours (4-connectivity in 2D, 6 in 3D) and wrapping across periodic axes.
//   2D periodic x: equivalent (digital-topology duality, 4/8) to an 8-connected chain of S cells
//     that winds around x with winding number != 0 -- the "wrapping band". Wall to wall: an
//     8-connected chain of S cells from the left column to the right column.
//   3D: equivalent to a 26-connected sheet of S cells that closes in x and y (or meets the side
//     walls) -- a wrapping in both directions, not merely a wrapping tube.
// Why separation: it is the topological condition for a surface inside the high-pressure set
// to exist at all (any K >= 1 graph surface lying in S is such a band), and it is one linear BFS.
// Masked cells are never in S.
#pragma once

#include <cstddef>

#include "liqcrit/field.hpp"

namespace liqcrit {

struct PercolationResult {
  bool percolates = false;                 // S separates bottom from top
  std::size_t cellsInSet = 0;              // |S|
  std::size_t cellsReachedFromBottom = 0;  // cells outside S connected to the bottom row
};

// Axis periodicity is read from the grid's axes (x, and y in 3D).
PercolationResult percolates(const FieldView& f, double sigmaN);

// Independent 2D check (the test oracle): BFS over 8-connected S cells carrying the unwrapped x
// offset; true when some cluster winds (periodic x) or spans wall to wall. 2D frames only.
bool percolatesByWinding2D(const FieldView& f, double sigmaN);

}  // namespace liqcrit
