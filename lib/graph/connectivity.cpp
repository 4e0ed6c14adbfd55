#include "graph/connectivity.hpp"

#include <algorithm>

namespace cubeswarm::graph {

void cut_vertices(const Ensemble& ensemble, std::vector<std::uint8_t>& result, CutVertexScratch& s) {
  const int n = ensemble.size();
  result.assign(n, 0);
  s.discovery.assign(n, -1);
  s.low.resize(n);
  s.parent.assign(n, kNoCube);
  s.next_face.assign(n, 0);
  s.stack.clear();
  int time = 0;
  const int faces = ensemble.num_faces();
  for (int root = 0; root < n; ++root) {
    if (s.discovery[root] >= 0) continue;
    int root_children = 0;
    s.discovery[root] = s.low[root] = time++;
    s.stack.push_back(root);
    while (!s.stack.empty()) {
      const int v = s.stack.back();
      if (s.next_face[v] < faces) {
        const int w = ensemble.neighbour(v, s.next_face[v]++);
        if (w == kNoCube) continue;
        if (s.discovery[w] < 0) {
          s.parent[w] = v;
          s.discovery[w] = s.low[w] = time++;
          if (v == root) ++root_children;
          s.stack.push_back(w);
        } else if (w != s.parent[v]) {
          s.low[v] = std::min(s.low[v], s.discovery[w]);
        }
        continue;
      }
      s.stack.pop_back();
      const int p = s.parent[v];
      if (p == kNoCube) continue;
      s.low[p] = std::min(s.low[p], s.low[v]);
      if (p != root && s.low[v] >= s.discovery[p]) result[p] = 1;
    }
    if (root_children > 1) result[root] = 1;
  }
}

std::vector<std::uint8_t> cut_vertices(const Ensemble& ensemble) {
  std::vector<std::uint8_t> result;
  CutVertexScratch scratch;
  cut_vertices(ensemble, result, scratch);
  return result;
}

namespace {

// Breadth-first search from one face neighbour of `cube`, avoiding it, over the cubes that `admit`
// accepts; true iff all face neighbours are reached. `slot` maps an admitted cell to a visited-flag
// index in [0, slots).
template <class Admit, class Slot>
bool neighbours_reach_each_other(const Ensemble& ensemble, int cube, std::size_t slots, Admit admit, Slot slot) {
  const auto& faces = ensemble.neighbours(cube);
  int wanted = 0;
  for (int f : faces) wanted += f != kNoCube;
  if (wanted <= 1) return true;
  thread_local std::vector<char> seen;
  thread_local std::vector<int> queue;
  seen.assign(slots, 0);
  queue.clear();
  seen[slot(ensemble.position(cube))] = 1;
  const int start = *std::find_if(faces.begin(), faces.end(), [](int f) { return f != kNoCube; });
  queue.push_back(start);
  seen[slot(ensemble.position(start))] = 1;
  int reached = 1;
  for (std::size_t head = 0; head < queue.size() && reached < wanted; ++head) {
    for (int w : ensemble.neighbours(queue[head])) {
      if (w == kNoCube) continue;
      const Cell c = ensemble.position(w);
      if (!admit(c) || seen[slot(c)]) continue;
      seen[slot(c)] = 1;
      if (std::find(faces.begin(), faces.end(), w) != faces.end()) ++reached;
      queue.push_back(w);
    }
  }
  return reached == wanted;
}

}  // namespace

bool removable(const Ensemble& ensemble, int cube) {
  return neighbours_reach_each_other(
      ensemble, cube, std::size_t(ensemble.size()), [](Cell) { return true; },
      [&](Cell c) { return std::size_t(ensemble.cube_at(c)); });
}

bool locally_removable(const Ensemble& ensemble, int cube, int radius) {
  if (radius < 1) {
    // The window holds the cube alone, none of its neighbours: whether they stay connected without it
    // cannot be seen, so only a cube with one neighbour is removable (and the search below would mark
    // its neighbours outside the window's flags).
    const auto& faces = ensemble.neighbours(cube);
    return std::count_if(faces.begin(), faces.end(), [](int f) { return f != kNoCube; }) <= 1;
  }
  const Cell centre = ensemble.position(cube);
  const int side = 2 * radius + 1, layers = ensemble.spans_depth() ? side : 1, z_radius = layers / 2;
  return neighbours_reach_each_other(
      ensemble, cube, std::size_t(side) * side * layers, [&](Cell c) { return chebyshev(c, centre) <= radius; },
      [&](Cell c) {
        return (std::size_t(c.z - centre.z + z_radius) * side + (c.y - centre.y + radius)) * side + (c.x - centre.x + radius);
      });
}

std::vector<int> connected_components(const Ensemble& ensemble) {
  const int n = ensemble.size();
  std::vector<int> label(n, -1), queue;
  int next = 0;
  for (int root = 0; root < n; ++root) {
    if (label[root] >= 0) continue;
    label[root] = next;
    queue.assign(1, root);
    for (std::size_t head = 0; head < queue.size(); ++head)
      for (int w : ensemble.neighbours(queue[head]))
        if (w != kNoCube && label[w] < 0) {
          label[w] = next;
          queue.push_back(w);
        }
    ++next;
  }
  return label;
}

}  // namespace cubeswarm::graph
