// Neighbour search: a Verlet list (pairs closer than r_i + r_j + skin) built from a cell list,
// periodic in x, rebuilt when some grain has moved more than skin/2 since the last build (then
// no pair can have come into contact unlisted). At each rebuild the free grains are sorted by
// cell (row-major in z, x) so that neighbours sit close in memory, and the contact law's
// per-pair state (the contact history) is carried over through the permutation.
// Reference: Allen & Tildesley, Computer Simulation of Liquids (2nd ed., 2017), section 5.3.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "../contact/pair_law_data.hpp"
#include "../world_state.hpp"

namespace liqcrit::sim {

namespace {

bool bothWalls(const World::State& s, std::size_t a, std::size_t b) {
  return a >= s.nFree && b >= s.nFree;
}

// Minimum-image shift of b relative to a.
double imageShift(double dx, double lx) {
  if (dx > 0.5 * lx) return -lx;
  if (dx < -0.5 * lx) return lx;
  return 0.0;
}

// The index in the previous list of new pair (a, b) (indices after the re-sort), or kNewContact:
// the old index of free grain a is order[a] (walls keep theirs); the pair was stored under
// either grain as first, so both short per-grain ranges are scanned.
std::uint32_t previousPair(const World::State& s, std::uint32_t a, std::uint32_t b) {
  const PairList& old = s.oldPairs;
  const std::uint32_t oa = a < s.nFree ? s.order[a] : a;
  const std::uint32_t ob = b < s.nFree ? s.order[b] : b;
  for (std::uint32_t k = old.firstBegin[oa]; k < old.firstBegin[oa + 1]; ++k)
    if (old.j[k] == ob) return k;
  for (std::uint32_t q = old.secondBegin[oa]; q < old.secondBegin[oa + 1]; ++q)
    if (old.i[old.secondPair[q]] == ob) return old.secondPair[q];
  return kNewContact;
}

}  // namespace

bool needsNeighbourRebuild(const World::State& s) {
  double maxD2 = s.freeMaxDisplacement2;  // the free grains' part comes from the drift
  if (s.nTop > 0) {
    const std::size_t k = s.nFree + s.nBottom;
    const double dx = s.g.x[k] - s.g.x0[k], dz = s.g.z[k] - s.g.z0[k];
    maxD2 = std::max(maxD2, dx * dx + dz * dz);
  }
  return !(4.0 * maxD2 <= s.skin * s.skin);  // NaN: rebuild, and the rebuild stops the run
}

namespace {
[[noreturn]] void unstable(const World::State& s, std::size_t k) {
  std::ostringstream os;
  os << "the run became unstable at t = " << s.time << " s (step " << s.steps << "): grain "
     << s.g.id[k] << " is at (x, z) = (" << s.g.x[k] << ", " << s.g.z[k]
     << ") m (a time step too long for the contact stiffness, or a force that overflowed)";
  throw std::runtime_error(os.str());
}
}  // namespace

namespace {

// The cell grid of a rebuild: ncx columns of width cw over the period, ncz rows of height cut
// (the largest pair reach) from zmin.
struct CellGrid {
  long ncx = 1, ncz = 1;
  double cw = 0.0, cut = 0.0, zmin = 0.0;
  std::size_t count() const { return static_cast<std::size_t>(ncx * ncz); }
  std::uint32_t of(const GrainArrays& g, std::size_t k) const {
    const long cx = std::min(ncx - 1, static_cast<long>(g.x[k] / cw));
    const long cz = std::min(ncz - 1, static_cast<long>((g.z[k] - zmin) / cut));
    return static_cast<std::uint32_t>(cz * ncx + cx);
  }
};

// Step 2: wrap x into [0, lx) and lay the cell grid over the current extent (a non-finite or
// exploded state stops the run here).
CellGrid layCells(World::State& s) {
  GrainArrays& g = s.g;
  const std::size_t n = g.size();
  const double lx = s.lx;
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(g.x[k]) || !std::isfinite(g.z[k])) unstable(s, k);
    g.x[k] = wrapX(g.x[k], lx);
    zmin = std::min(zmin, g.z[k]);
    zmax = std::max(zmax, g.z[k]);
  }
  CellGrid c;
  c.cut = 2.0 * s.maxRadius + s.skin;
  if (!((zmax - zmin) / c.cut < 1e7))
    throw std::runtime_error("the run became unstable at t = " + std::to_string(s.time) +
                             " s (step " + std::to_string(s.steps) + "): the grains spread over " +
                             std::to_string(zmax - zmin) + " m across the layer");
  c.ncx = std::max(1L, static_cast<long>(std::floor(lx / c.cut)));
  c.cw = lx / static_cast<double>(c.ncx);
  c.ncz = static_cast<long>(std::floor((zmax - zmin) / c.cut)) + 1;
  c.zmin = zmin;
  return c;
}

// Steps 3 and 4: the spatial sort of the free grains (counting sort by cell; stable, so
// deterministic), then every grain binned (free grains land in index order within a cell).
void sortAndBin(World::State& s, const CellGrid& cells) {
  GrainArrays& g = s.g;
  const std::size_t n = g.size(), ncell = cells.count();
  s.cellStart.assign(ncell + 1, 0);
  s.cellOf.resize(n);
  for (std::size_t k = 0; k < s.nFree; ++k) s.cellStart[(s.cellOf[k] = cells.of(g, k)) + 1] += 1;
  for (std::size_t c = 0; c < ncell; ++c) s.cellStart[c + 1] += s.cellStart[c];
  s.order.resize(s.nFree);
  s.cursor.assign(s.cellStart.begin(), s.cellStart.end() - 1);
  for (std::size_t k = 0; k < s.nFree; ++k)
    s.order[s.cursor[s.cellOf[k]]++] = static_cast<std::uint32_t>(k);
  g.permuteFront(s.order, s.scratch, s.scratchId);

  s.cellStart.assign(ncell + 1, 0);
  for (std::size_t k = 0; k < n; ++k) s.cellStart[(s.cellOf[k] = cells.of(g, k)) + 1] += 1;
  for (std::size_t c = 0; c < ncell; ++c) s.cellStart[c + 1] += s.cellStart[c];
  s.cellGrains.resize(n);
  s.cursor.assign(s.cellStart.begin(), s.cellStart.end() - 1);
  for (std::size_t k = 0; k < n; ++k)
    s.cellGrains[s.cursor[s.cellOf[k]]++] = static_cast<std::uint32_t>(k);
}

// Step 5: pairs, each free grain i against grains j > i in the 3 x 3 cells around it, for the
// free grains [a0, a1) into `out`; firstBegin[a] is set to a's first pair's index in `out`.
void listPairsOf(const World::State& s, const CellGrid& cells, std::size_t a0, std::size_t a1,
                 PairChunk& out, std::uint32_t* firstBegin) {
  const GrainArrays& g = s.g;
  const long ncx = cells.ncx, ncz = cells.ncz;
  out.i.clear();
  out.j.clear();
  out.shiftX.clear();
  long dxs[3] = {-1, 0, 1};
  int ndx = ncx >= 3 ? 3 : static_cast<int>(ncx);  // fewer columns: visit each once
  const long dxStart = ncx >= 3 ? 0 : 1;
  for (std::size_t a = a0; a < a1; ++a) {
    firstBegin[a] = static_cast<std::uint32_t>(out.i.size());
    const long cz = static_cast<long>(s.cellOf[a]) / ncx, cx = static_cast<long>(s.cellOf[a]) % ncx;
    for (long dz = -1; dz <= 1; ++dz) {
      const long z = cz + dz;
      if (z < 0 || z >= ncz) continue;
      for (int q = 0; q < ndx; ++q) {
        long xcell = cx + dxs[dxStart + q];
        xcell += xcell < 0 ? ncx : (xcell >= ncx ? -ncx : 0);
        const std::uint32_t c = static_cast<std::uint32_t>(z * ncx + xcell);
        for (std::uint32_t m = s.cellStart[c]; m < s.cellStart[c + 1]; ++m) {
          const std::uint32_t b = s.cellGrains[m];
          if (b <= a || bothWalls(s, a, b)) continue;
          double dx = g.x[b] - g.x[a];
          const double shift = imageShift(dx, s.lx);
          dx += shift;
          const double dz2 = g.z[b] - g.z[a];
          const double reach = g.radius[a] + g.radius[b] + s.skin;
          if (dx * dx + dz2 * dz2 < reach * reach) {
            out.i.push_back(static_cast<std::uint32_t>(a));
            out.j.push_back(b);
            out.shiftX.push_back(shift);
          }
        }
      }
    }
  }
}

// Step 5 over all free grains: on threads (options.threads, above parallelMinItems grains), each
// listing a block of first grains, then the blocks' lists joined in order, so that the list is
// the same for any thread count.
void listPairs(World::State& s, const CellGrid& cells) {
  PairList& p = s.pairs;
  const std::size_t n = s.g.size();
  p.firstBegin.assign(n + 1, 0);
  const int nt = threadsFor(s, s.nFree);
  s.pairChunks.resize(static_cast<std::size_t>(nt));
  std::uint32_t* fb = p.firstBegin.data();
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
    const int t = omp_get_thread_num();
    listPairsOf(s, cells, blockBegin(s.nFree, nt, t), blockBegin(s.nFree, nt, t + 1),
                s.pairChunks[static_cast<std::size_t>(t)], fb);
  }
  std::size_t np = 0;
  for (const PairChunk& c : s.pairChunks) np += c.i.size();
  p.i.resize(np);
  p.j.resize(np);
  p.shiftX.resize(np);
  std::size_t at = 0;
  for (int t = 0; t < nt; ++t) {
    const PairChunk& c = s.pairChunks[static_cast<std::size_t>(t)];
    std::copy(c.i.begin(), c.i.end(), p.i.begin() + static_cast<long>(at));
    std::copy(c.j.begin(), c.j.end(), p.j.begin() + static_cast<long>(at));
    std::copy(c.shiftX.begin(), c.shiftX.end(), p.shiftX.begin() + static_cast<long>(at));
    for (std::size_t a = blockBegin(s.nFree, nt, t); a < blockBegin(s.nFree, nt, t + 1); ++a)
      fb[a] += static_cast<std::uint32_t>(at);
    at += c.i.size();
  }
  for (std::size_t a = s.nFree; a <= n; ++a) fb[a] = static_cast<std::uint32_t>(np);
}

// Step 6: the law's per-pair data (constants from the reduced mass, state carried over from the
// previous list; the law's own business, pair_law_data.hpp), this step's force slots and the
// gather index.
void finishPairs(World::State& s, bool haveOld) {
  const GrainArrays& g = s.g;
  PairList& p = s.pairs;
  const std::size_t n = g.size(), np = p.i.size();
  p.fx.assign(np, 0.0);
  p.fz.assign(np, 0.0);
  p.ti.assign(np, 0.0);
  p.tj.assign(np, 0.0);
  p.secondBegin.assign(n + 1, 0);
  s.carriedFrom.resize(np);
  s.pairReducedMass.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t a = p.i[k], b = p.j[k];
    const double ma = g.mass[a];
    s.pairReducedMass[k] = b < s.nFree ? ma * g.mass[b] / (ma + g.mass[b]) : ma;
    s.carriedFrom[k] = haveOld ? previousPair(s, a, b) : kNewContact;
    p.secondBegin[b + 1] += 1;
  }
  p.law->rebuild(s.carriedFrom, s.pairReducedMass);
  for (std::size_t k = 0; k < n; ++k) p.secondBegin[k + 1] += p.secondBegin[k];
  p.secondPair.resize(np);
  s.order.assign(p.secondBegin.begin(), p.secondBegin.end() - 1);
  for (std::size_t k = 0; k < np; ++k)
    p.secondPair[s.order[p.j[k]]++] = static_cast<std::uint32_t>(k);
}

}  // namespace

void rebuildNeighbours(World::State& s) {
  PairList& p = s.pairs;
  // 1. Keep the previous list (indices before the re-sort) to carry the contact history over
  // (the law's per-pair data keeps its own previous states, pair_law_data.hpp).
  PairList& old = s.oldPairs;
  std::swap(old.i, p.i);
  std::swap(old.j, p.j);
  std::swap(old.firstBegin, p.firstBegin);
  std::swap(old.secondBegin, p.secondBegin);
  std::swap(old.secondPair, p.secondPair);
  const bool haveOld = old.firstBegin.size() == s.g.size() + 1;
  const CellGrid cells = layCells(s);  // 2.
  sortAndBin(s, cells);                // 3, 4.
  listPairs(s, cells);                 // 5.
  finishPairs(s, haveOld);             // 6.
  s.g.x0 = s.g.x;
  s.g.z0 = s.g.z;
  balanceBlocks(s);
  s.profile.neighbourRebuilds += 1;
}

void balanceBlocks(World::State& s) {
  const int nt = stepThreads(s);
  s.freeBlocks.clear();
  if (nt <= 1) return;
  const PairList& p = s.pairs;
  // Work of free grain g, in units of one grain's integration (about 1 ns): its pairs as first
  // grain (the contact law, about 5 each, then the contiguous part of its sum) and as second
  // grain (the indirect part of its sum, about 1 each); from the one-thread profile.
  auto work = [&](std::size_t g) -> std::uint64_t {
    return 1 + 5 * std::uint64_t{p.firstBegin[g + 1] - p.firstBegin[g]} +
           std::uint64_t{p.secondBegin[g + 1] - p.secondBegin[g]};
  };
  std::uint64_t total = 0;
  for (std::size_t g = 0; g < s.nFree; ++g) total += work(g);
  s.freeBlocks.assign(static_cast<std::size_t>(nt) + 1, s.nFree);
  s.freeBlocks[0] = 0;
  std::uint64_t done = 0;
  std::size_t g = 0;
  for (int t = 1; t < nt; ++t) {
    const std::uint64_t target =
        total * static_cast<std::uint64_t>(t) / static_cast<std::uint64_t>(nt);
    while (g < s.nFree && done < target) done += work(g++);
    s.freeBlocks[static_cast<std::size_t>(t)] = g;
  }
}

std::vector<PairKey> bruteForcePairs(const World::State& s) {
  std::vector<PairKey> out;
  const GrainArrays& g = s.g;
  for (std::size_t a = 0; a < g.size(); ++a)
    for (std::size_t b = a + 1; b < g.size(); ++b) {
      if (bothWalls(s, a, b)) continue;
      double dx = wrapX(g.x[b], s.lx) - wrapX(g.x[a], s.lx);
      const double shift = imageShift(dx, s.lx);
      dx += shift;
      const double dz = g.z[b] - g.z[a];
      const double reach = g.radius[a] + g.radius[b] + s.skin;
      if (dx * dx + dz * dz < reach * reach) {
        const bool swap = g.id[a] > g.id[b];
        out.push_back({swap ? g.id[b] : g.id[a], swap ? g.id[a] : g.id[b], swap ? -shift : shift});
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<PairKey> listedPairs(const World::State& s) {
  std::vector<PairKey> out;
  const GrainArrays& g = s.g;
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const std::uint32_t a = g.id[s.pairs.i[k]], b = g.id[s.pairs.j[k]];
    const double shift = s.pairs.shiftX[k];
    out.push_back({std::min(a, b), std::max(a, b), a < b ? shift : -shift});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace liqcrit::sim
