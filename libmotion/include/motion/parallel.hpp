#pragma once
// Running independent pieces of work on all cores.

#include <cstddef>
#include <functional>

namespace motion {

/// The number of threads `threads` asks for: itself when positive (at most four per core), else all
/// cores (at least 1).
int thread_count(int threads);

/// Calls work(n) once for every n in [0, count), on thread_count(threads) threads (the caller's
/// among them), in no fixed order. The first exception thrown stops the rest and is rethrown here.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

/// parallel_for that runs every piece even when some throw, then rethrows the exception of the
/// lowest n that threw: the error reported (say the first bad file of a list) does not depend on
/// the threads or their timing.
void parallel_for_lowest_error(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

/// How many workers parallel_for_workers runs for `count` pieces: at most thread_count(threads).
int worker_count(std::size_t count, int threads);

/// parallel_for that also tells each call which worker runs it, in [0, worker_count(count,
/// threads)): one worker's calls come one at a time, so each may keep a workspace of its own.
void parallel_for_workers(std::size_t count, int threads, const std::function<void(int, std::size_t)>& work);

}  // namespace motion
