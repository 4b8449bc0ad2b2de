#pragma once
// One pseudo-iteration of a multi-block overset solution as a oneTBB flow graph, built once and
// replayed (docs/overset.md, "The flow graph"): a node per block sweep (residual + LU-SGS + BCs), a
// gather and a scatter node per donor -> receiver link, and a serial reduction node.
//
//   start ─► sweep_b ─┬─► gather_e (e: donor d → receiver r; after sweep_d: RAW)
//                     │      └─► scatter_e (after sweep_r, which reads r's receivers, and
//                     │                     after every gather that reads block r: WAR)
//                     └─────────────► reduce (after every sweep and scatter)
//
// A gather interpolates from the donor's q into the link's own buffer, a scatter writes the
// buffer into the receiver's q: so a chained donor (a corner that is a receiver of its own
// block) is always read before it is overwritten, and the result never depends on the order
// the scheduler picks. A gather starts as soon as its donor is swept, a scatter as soon as
// its receiver is swept and read: exchanges between small blocks run while a large block
// is still sweeping.
//
// A oneTBB flow graph runs its nodes in the task_arena that was current when the graph was
// constructed; so the graph is built inside the solver's arena (built outside, it would run
// on the process's default arena with every core, whatever the solver's thread count).
#include <chrono>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

namespace flapsim::graph {

class PseudoGraph {
 public:
  struct Bodies {
    std::function<void(int)> sweep;     // block b
    std::function<void(int)> gather;    // link e
    std::function<void(int)> scatter;   // link e
    std::function<void()> reduce;
  };
  // links[e] = {donor, receiver}; every node runs in `arena`.
  PseudoGraph(tbb::task_arena& arena, int blocks, const std::vector<std::pair<int, int>>& links, Bodies bodies);
  // One pseudo-iteration (in the arena).
  void run();

  // Per-node timing of the last run (seconds from its start), for the overlap figure.
  struct Span { int kind; int index; double t0, t1; };   // kind 0 sweep, 1 gather, 2 scatter
  bool profile = false;
  const std::vector<Span>& spans() const { return spans_; }

 private:
  using Node = tbb::flow::continue_node<tbb::flow::continue_msg>;
  tbb::task_arena& arena_;
  std::unique_ptr<tbb::flow::graph> g_;
  std::unique_ptr<tbb::flow::broadcast_node<tbb::flow::continue_msg>> start_;
  std::vector<std::unique_ptr<Node>> sweep_, gather_, scatter_;
  std::unique_ptr<Node> reduce_;
  Bodies f_;
  std::vector<Span> spans_;
  std::chrono::steady_clock::time_point t0_;
  template <class F> void timed(int kind, int index, F&& f);
  void build(int blocks, const std::vector<std::pair<int, int>>& links);
};

}  // namespace flapsim::graph
