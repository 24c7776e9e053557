#pragma once
// The time one cache line takes to go from one thread to another and back (ns): what a threaded
// loop pays for each line one core wrote and the other reads next, as the force passes do for
// the neighbours across the boundary between the two threads' particles. On a virtual machine it
// moves with where the host puts the two hardware threads (one last-level cache or two), so
// `vem bench` measures it beside every timing on more than one thread.
namespace vem::bench {

// Median over `batches` of the mean round trip in a batch of `per_batch` round trips, between
// this thread and one it starts for the purpose (ns). NaN on a machine with one hardware thread,
// where the partner could only run when this thread is descheduled (milliseconds per trip).
double cache_line_round_trip_ns(int batches = 9, int per_batch = 2000);

}  // namespace vem::bench
