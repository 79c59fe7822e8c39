#include "model/fragments.hpp"

#include <algorithm>
#include <numeric>

namespace pdshell {

Index Fragments::at_least(Index n) const {
  return static_cast<Index>(
      std::count_if(sizes.begin(), sizes.end(), [n](Index s) { return s >= n; }));
}

Fragments find_fragments(const ShellModel& model) {
  const PointCloud& cl = model.cloud();
  const Bonds& b = model.bonds();
  const Index n = cl.n_points();
  // Union-find over points, with path halving and union by index (the smaller root wins, so
  // the result does not depend on the bond order).
  std::vector<Index> root(n);
  std::iota(root.begin(), root.end(), Index{0});
  auto find = [&](Index p) {
    while (root[p] != p) p = root[p] = root[root[p]];
    return p;
  };
  for (Index k = 0; k < cl.n_owners(); ++k) {
    const Index P = cl.owner_point[k];
    if (cl.fictitious[P]) continue;
    for (BondIndex i = b.offset[k]; i < b.offset[k + 1]; ++i) {
      if (!b.intact[i]) continue;
      const Index Q = cl.owner_point[b.nbr[i]];
      if (cl.fictitious[Q]) continue;
      const Index a = find(P), c = find(Q);
      if (a != c) root[std::max(a, c)] = std::min(a, c);
    }
  }
  Fragments f;
  f.id.assign(n, -1);
  std::vector<Index> of_root(n, -1);
  for (Index p = 0; p < n; ++p) {
    if (cl.fictitious[p]) continue;
    Index& r = of_root[find(p)];
    if (r < 0) r = static_cast<Index>(f.sizes.size()), f.sizes.push_back(0);
    f.id[p] = r;
    ++f.sizes[r];
  }
  std::sort(f.sizes.begin(), f.sizes.end(), std::greater<>());
  return f;
}

}  // namespace pdshell
