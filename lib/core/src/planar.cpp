#include "liqcrit/planar.hpp"

namespace liqcrit {

BasicMetrics computeBasicMetrics(const FieldView& f) {
  BasicMetrics m;
  const Grid& g = *f.grid;
  double sum = 0.0;
  for (std::size_t k = 0; k < g.nz(); ++k) {
    for (std::size_t j = 0; j < g.ny(); ++j) {
      const double* row = f.values + g.index(k, j, 0);
      for (std::size_t i = 0; i < g.nx(); ++i) {
        const double v = row[i];
        if (isMissing(v)) continue;
        sum += v;
        if (m.validCells == 0 || v > m.max) {
          m.max = v;
          m.maxK = k;
          m.maxJ = j;
          m.maxI = i;
        }
        ++m.validCells;
      }
    }
  }
  if (m.validCells > 0) m.mean = sum / static_cast<double>(m.validCells);
  return m;
}

std::vector<double> rowProfile(const FieldView& f, std::vector<std::size_t>* rowValid) {
  const Grid& g = *f.grid;
  const std::size_t n = g.rowCells();
  std::vector<double> profile(g.nz(), kMissing);
  if (rowValid) rowValid->assign(g.nz(), 0);
  for (std::size_t k = 0; k < g.nz(); ++k) {
    const double* row = f.values + k * n;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t c = 0; c < n; ++c) {
      if (isMissing(row[c])) continue;
      sum += row[c];
      ++count;
    }
    if (count > 0) profile[k] = sum / static_cast<double>(count);
    if (rowValid) (*rowValid)[k] = count;
  }
  return profile;
}

std::vector<ZInterval> profileIntervals(const std::vector<double>& zc, const std::vector<double>& p,
                                        double threshold) {
  std::vector<ZInterval> out;
  const std::size_t n = p.size();
  std::size_t k = 0;
  while (k < n) {
    if (isMissing(p[k])) {
      ++k;
      continue;
    }
    // A run of valid rows [k, last].
    bool inside = p[k] >= threshold;
    double start = zc[k];
    std::size_t last = k;
    while (last + 1 < n && !isMissing(p[last + 1])) {
      const double pa = p[last], pb = p[last + 1];
      const double za = zc[last], zb = zc[last + 1];
      const bool nextInside = pb >= threshold;
      if (inside != nextInside) {
        const double zc0 = za + (threshold - pa) / (pb - pa) * (zb - za);
        if (inside) {
          out.push_back({start, zc0});
        } else {
          start = zc0;
        }
        inside = nextInside;
      }
      ++last;
    }
    if (inside) out.push_back({start, zc[last]});
    k = last + 1;
  }
  return out;
}

PlanarResult computePlanar(const FieldView& f, double sigmaN) {
  PlanarResult r;
  r.profile = rowProfile(f, &r.rowValid);
  for (std::size_t k = 0; k < r.profile.size(); ++k) {
    const double v = r.profile[k];
    if (isMissing(v)) continue;
    if (isMissing(r.bestAverage) || v > r.bestAverage) {
      r.bestAverage = v;
      r.bestRow = k;
    }
  }
  if (!isMissing(r.bestAverage)) {
    r.bestZ = f.grid->z.centres[r.bestRow];
    r.liquefied = r.bestAverage >= sigmaN;
    r.margin = (r.bestAverage - sigmaN) / sigmaN;
  }
  r.intervals = profileIntervals(f.grid->z.centres, r.profile, sigmaN);
  return r;
}

}  // namespace liqcrit
