#pragma once
// Static work splitting over std::threads. Each index's result depends only on the index, never
// on the thread that ran it, so results are identical for any thread count.
#include <cstddef>
#include <functional>

namespace mdp {

int hardware_threads();
/// Calls fn(i, worker) for i in [0, n) on up to `threads` workers (<= 0: all cores), with dynamic
/// load balancing. The first exception thrown is rethrown in the caller after all workers stop.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t i, int worker)>& fn);

}  // namespace mdp
