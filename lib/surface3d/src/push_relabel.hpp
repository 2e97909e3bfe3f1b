// A FIFO push-relabel maximum preflow (Goldberg & Tarjan, J. ACM 35(4), 1988) with the
// gap and global-relabelling heuristics (Cherkassky & Goldberg, Algorithmica 19, 1997), written
// for the closure graphs of liqcrit_surface3d: terminals are implicit (source arcs are initial
// excess, sink arcs a per-node capacity), internal arcs are stored in CSR with paired reverses,
// and infinite capacities are IEEE infinity.
//
// Only the first phase runs: it ends with a maximum preflow, and the nodes that cannot reach the
// sink in its residual graph form the MAXIMAL source side of a minimum cut.
#pragma once

#include <cstdint>
#include <vector>

namespace liqcrit::detail {

struct PreflowGraph {
  std::size_t n = 0;                 // nodes (sink implicit)
  std::vector<std::uint32_t> first;  // n + 1 offsets into the arc arrays
  std::vector<std::uint32_t> head;   // arc target
  std::vector<std::uint32_t> rev;    // index of the paired reverse arc
  std::vector<double> res;           // residual capacity (may be +infinity)
  std::vector<double> excess;        // initial excess (saturated source arcs)
  std::vector<double> sinkCap;       // residual capacity of v -> t
};

// Returns 1 for nodes on the maximal source side (cannot reach t at the end).
std::vector<std::uint8_t> maximalSourceSide(PreflowGraph& g, double eps);

}  // namespace liqcrit::detail
