// Graph path vs dense conv2d path of the paper's [1, 64, 512, 32] policies (issue 3), plus the gather
// kernel vs index_select and the machine's matrix-product rate. Prints markdown tables (docs/gnn.md).
//
//   build-gnn/bin/bench_gnn [--quick]      (2 torch threads; run on an otherwise idle machine)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include "gnn/dense_reference.hpp"
#include "gnn/gather_sum.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "gnn/stencil_conv.hpp"
#include "graph/allocator.hpp"
#include "graph/cell.hpp"
#include "graph/lattice.hpp"

namespace {

using namespace cubeswarm;
using graph::Cell;

constexpr int kThreads = 2;
constexpr int kBatch = 64;
// Dense batches are cut so that one layer's activations stay below this many floats (~1 GiB).
constexpr double kDenseFloatBudget = 2.5e8;

// SPEC §3 random growth: a uniformly drawn empty face neighbour of the current cubes, until n.
std::vector<Cell> random_growth(int n, std::mt19937_64& rng) {
  std::vector<Cell> cells{{0, 0}}, frontier;
  std::set<Cell> used{{0, 0}}, in_frontier;
  const auto add_frontier = [&](Cell c) {
    for (int f = 0; f < graph::Lattice::square().num_faces(); ++f) {  // the square lattice's faces, not the cube's
      const Cell d = graph::kFaceOffsets[f];
      if (!used.count(c + d) && in_frontier.insert(c + d).second) frontier.push_back(c + d);
    }
  };
  add_frontier({0, 0});
  while (int(cells.size()) < n) {
    const std::size_t pick = std::size_t(rng() % frontier.size());
    const Cell next = frontier[pick];
    frontier[pick] = frontier.back();
    frontier.pop_back();
    in_frontier.erase(next);
    used.insert(next);
    cells.push_back(next);
    add_frontier(next);
  }
  return cells;
}

std::vector<Cell> staircase(int n) {
  std::vector<Cell> cells;
  for (int i = 0; int(cells.size()) < n; ++i) {
    cells.push_back({i, i});
    if (int(cells.size()) < n) cells.push_back({i + 1, i});
  }
  return cells;
}

std::vector<Cell> l_shape(int n) {
  std::vector<Cell> cells;
  const int arm = (n + 1) / 2;
  for (int x = 0; x < arm; ++x) cells.push_back({x, 0});
  for (int y = 1; int(cells.size()) < n; ++y) cells.push_back({0, y});
  return cells;
}

struct Workload {
  std::string shape;
  int n;
  std::vector<std::unique_ptr<graph::Ensemble>> ensembles;
  std::vector<const graph::Ensemble*> views(std::size_t count) const {
    std::vector<const graph::Ensemble*> v;
    for (std::size_t i = 0; i < std::min(count, ensembles.size()); ++i) v.push_back(ensembles[i].get());
    return v;
  }
};

Workload make_workload(const std::string& shape, int n) {
  Workload w{shape, n, {}};
  std::mt19937_64 rng(std::uint64_t(n) * 7919);
  for (int i = 0; i < kBatch; ++i) {
    const std::vector<Cell> cells = shape == "random" ? random_growth(n, rng) : shape == "staircase" ? staircase(n) : l_shape(n);
    w.ensembles.push_back(std::make_unique<graph::Ensemble>(cells));
  }
  return w;
}

double seconds_of(const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One warm-up round, then rounds running every candidate once, up to 20 rounds or 3 s; the fastest run
// of each. Interleaving exposes all candidates to the same disturbance by other processes.
std::vector<double> best_seconds(const std::vector<std::function<void()>>& runs) {
  std::vector<double> best(runs.size(), 1e300), warm_up(runs.size());
  double spent = 0;
  for (int round = 0; round <= 20 && (round < 2 || spent < 3.0); ++round) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (round > 0 && warm_up[i] > 1.0) continue;  // a slow warm-up is its own measurement
      const double t = seconds_of(runs[i]);
      if (round == 0) warm_up[i] = t;
      if (round > 0 || t > 1.0) best[i] = std::min(best[i], t);
      spent += t;
    }
  }
  return best;
}
double best_seconds(const std::function<void()>& run) { return best_seconds(std::vector<std::function<void()>>{run})[0]; }

double matmul_gflops(std::int64_t m, std::int64_t k, std::int64_t n) {
  const torch::Tensor a = torch::randn({m, k}), b = torch::randn({k, n});
  torch::Tensor c = torch::empty({m, n});
  const double t = best_seconds([&] { torch::mm_out(c, a, b); });
  return 2.0 * m * k * n / t / 1e9;
}

// Useful floating-point operations of the graph path's forward: the layers' matrix products.
double graph_flops(const gnn::PolicyNetImpl& net, std::int64_t nodes) {
  double flops = 0;
  for (const gnn::StencilConv& layer : net.layers())
    flops += 2.0 * double(layer->spec().output_blocks() * nodes) * double(layer->weight.size(0)) * double(layer->weight.size(1));
  return flops;
}

// The dense path's forward: every pixel of every image, full kernels, blocks stacked.
double dense_flops(const gnn::PolicyNetImpl& net, double pixels) {
  double flops = 0;
  for (const gnn::StencilConv& layer : net.layers()) {
    const auto& s = layer->spec();
    flops += 2.0 * pixels * double(s.output_blocks() * s.out_channels) * double(s.input_blocks() * s.in_channels) * s.kernel * s.kernel;
  }
  return flops;
}

struct Path {
  std::function<gnn::PolicyOutput()> forward;
  int batch = 0;
  double forward_seconds = 0, backward_seconds = 0;  // per ensemble (backward = forward + backward)
};

void time_paths(std::vector<Path>& paths) {
  std::vector<std::function<void()>> forward_runs, backward_runs;
  for (const Path& p : paths) {
    forward_runs.push_back([&p] {
      torch::NoGradGuard no_grad;
      p.forward();
    });
    backward_runs.push_back([&p] {
      const gnn::PolicyOutput out = p.forward();
      (out.logits.sum() + out.value.sum()).backward();
    });
  }
  const std::vector<double> forward = best_seconds(forward_runs), backward = best_seconds(backward_runs);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    paths[i].forward_seconds = forward[i] / paths[i].batch;
    paths[i].backward_seconds = backward[i] / paths[i].batch;
  }
}

double pixels_of(const std::vector<const graph::Ensemble*>& ensembles, int fixed) {
  int h = fixed, w = fixed;
  for (const auto* e : ensembles)
    if (!fixed) {
      h = std::max(h, e->bounds().height());
      w = std::max(w, e->bounds().width());
    }
  return double(h) * w * double(ensembles.size());
}

int widest_rows(const gnn::PolicyNetImpl& net) {
  std::int64_t rows = 1;
  for (const gnn::StencilConv& layer : net.layers()) rows = std::max(rows, layer->spec().output_blocks() * layer->spec().out_channels);
  return int(rows);
}

void print_cell(const char* fmt, double v, bool valid) {
  if (valid) std::printf(fmt, v); else std::printf(" — |");
}

void compare_paths(gnn::PolicyNetImpl& net, const std::string& label, const Workload& w, double mm_rate, bool quick) {
  const auto views = w.views(kBatch);
  const gnn::GraphBatch batch = gnn::make_batch(views, net.config().kernel);
  std::vector<Path> paths{{[&] { return net.forward(batch); }, kBatch}};
  const double gflop = graph_flops(net, batch.num_nodes()) / kBatch / 1e9;

  // Dense: bounding boxes, and the fixed (2N+1)² grid for N <= 100; batches cut to the memory budget.
  int dense_index[2] = {-1, -1};
  std::vector<std::vector<const graph::Ensemble*>> parts(2);
  std::string skipped;
  for (int mode = 0; mode < 2; ++mode) {
    const int fixed = mode == 1 ? 2 * w.n + 1 : 0;
    if (mode == 1 && w.n > 100) continue;
    const double per_image = pixels_of({views[0]}, fixed);
    const double est_seconds = dense_flops(net, per_image) * 3 / (mm_rate * 1e9);
    if (est_seconds > (quick ? 0.5 : 15.0)) {
      skipped += (mode ? " fixed" : " bbox") + std::string(" est. ") + std::to_string(int(est_seconds + 0.5)) + " s/ens";
      continue;
    }
    // Also keep one timed dense call near 2 s: results are per ensemble either way.
    const double fit = std::min(kDenseFloatBudget / (per_image * widest_rows(net)), 2.0 / est_seconds);
    parts[mode] = w.views(std::size_t(std::clamp(fit, 1.0, double(kBatch))));
    dense_index[mode] = int(paths.size());
    paths.push_back({[&net, &parts, mode, fixed] { return gnn::dense_forward(net, parts[mode], gnn::DenseGrid{fixed}); },
                     int(parts[mode].size())});
  }
  time_paths(paths);
  const Path& graph = paths[0];
  std::printf("| %s | %s | %d | %.3f |", label.c_str(), w.shape.c_str(), w.n, graph.forward_seconds * 1e3);
  std::printf(" %.3f | %.1f | %.2f |", graph.backward_seconds * 1e3, gflop / graph.forward_seconds,
              graph.forward_seconds * mm_rate / gflop);
  for (int mode = 0; mode < 2; ++mode) {
    const bool ran = dense_index[mode] >= 0;
    const Path& dense = paths[ran ? dense_index[mode] : 0];
    print_cell(" %.3f |", dense.forward_seconds * 1e3, ran);
    print_cell(" %.1f |", dense.forward_seconds / graph.forward_seconds, ran);
    print_cell(" %.1f |", dense.backward_seconds / graph.backward_seconds, ran);
  }
  std::printf(" %s |\n", skipped.c_str());
  std::fflush(stdout);
}

// The custom gather against the index_select formulation on the cnn 3×3 64-channel layer.
void compare_gather(const Workload& w) {
  const auto views = w.views(kBatch);
  const gnn::GraphBatch batch = gnn::make_batch(views, 3);
  const gnn::LayerSpec spec{gnn::Tying::kNone, 3, 64, 512};
  const gnn::GatherTable table = gnn::make_gather_table(spec, batch);
  const torch::Tensor h = torch::randn({batch.num_nodes(), 64}).requires_grad_();
  const torch::Tensor padded_index = batch.neighbours.reshape({-1});
  const auto via_index_select = [&] {
    const torch::Tensor padded = torch::cat({h, torch::zeros({1, 64})});
    return padded.index_select(0, padded_index).view({batch.num_nodes(), -1});
  };
  const std::vector<double> t = best_seconds(std::vector<std::function<void()>>{
      [&] { torch::NoGradGuard g; gnn::gather_sum(h, table); },
      [&] { torch::NoGradGuard g; via_index_select(); },
      [&] { gnn::gather_sum(h, table).sum().backward(); },
      [&] { via_index_select().sum().backward(); }});
  const double custom_f = t[0], select_f = t[1], custom_fb = t[2], select_fb = t[3];
  std::printf("| %s | %d | %lld | %.2f | %.2f | %.2f | %.2f |\n", w.shape.c_str(), w.n, (long long)batch.num_nodes(),
              custom_f * 1e3, select_f * 1e3, custom_fb * 1e3, select_fb * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && !std::strcmp(argv[1], "--quick");
  // As the cubeswarm binary: reuse freed memory instead of faulting in fresh pages for every tensor.
  const bool reuse = keep_freed_memory_for_reuse();
  at::set_num_threads(kThreads);
  std::printf("torch threads: %d, freed memory reused: %s\n\n", at::get_num_threads(), reuse ? "yes" : "no");
  const double mm_layer = matmul_gflops(64000, 576, 512), mm_square = matmul_gflops(2048, 2048, 2048);
  const double mm_rate = std::max(mm_layer, mm_square);
  std::printf("matrix product rate (float): %.1f GFLOP/s for [64000x576]@[576x512], %.1f GFLOP/s for 2048^3\n\n", mm_layer,
              mm_square);

  struct Net {
    std::string label;
    gnn::ModelConfig config;
  };
  const std::vector<Net> nets = {{"cnn 3x3", {"cnn", 3, {1, 64, 512, 32}}},
                                 {"rot 3x3", {"rot", 3, {1, 64, 512, 32}}},
                                 {"mr 5x5", {"mr", 5, {1, 64, 512, 32}}}};
  std::vector<Workload> workloads;
  for (const int n : quick ? std::vector<int>{9, 100} : std::vector<int>{9, 100, 1000})
    for (const std::string shape : {"random", "staircase", "L"}) workloads.push_back(make_workload(shape, n));

  std::printf("Times per ensemble in ms (graph: batch %d; dense: batches cut to ~1 GiB activations and ~2 s per call), float.\n"
              "flop x = graph forward time / (its matmul flops at the measured rate).\n\n", kBatch);
  std::printf("| net | shape | N | graph fwd | graph fwd+bwd | graph GFLOP/s | flop x | bbox fwd | bbox/graph fwd | "
              "bbox/graph fwd+bwd | fixed fwd | fixed/graph fwd | fixed/graph fwd+bwd | not run |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Net& spec : nets) {
    gnn::PolicyNet net(spec.config);
    gnn::orthogonal_init(*net, 1);
    for (const Workload& w : workloads) compare_paths(*net, spec.label, w, mm_rate, quick);
  }

  std::printf("\nGather of the cnn 3x3 64-channel layer, whole batch, ms: custom gather_sum vs index_select.\n\n");
  std::printf("| shape | N | nodes | gather fwd | index_select fwd | gather fwd+bwd | index_select fwd+bwd |\n|---|---|---|---|---|---|---|\n");
  for (const Workload& w : workloads)
    if (w.shape != "L") compare_gather(w);
  return 0;
}
