#include "utm/parallel_chunks.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace utm {

void forEachChunk(std::size_t n, std::size_t chunk, int threads,
                  const std::function<void(int worker, std::size_t begin, std::size_t end)>& body) {
  if (chunk < 1 || threads < 1) {
    throw std::invalid_argument("forEachChunk: chunk " + std::to_string(chunk) + " and threads " +
                                std::to_string(threads) + " must be >= 1");
  }
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const auto workers = static_cast<int>(std::min<std::size_t>(threads, chunks));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(workers, 1)));
  const auto run = [&](int worker) {
    try {
      for (std::size_t c = static_cast<std::size_t>(worker); c < chunks;
           c += static_cast<std::size_t>(workers)) {
        body(worker, c * chunk, std::min(n, (c + 1) * chunk));
      }
    } catch (...) {
      errors[static_cast<std::size_t>(worker)] = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  std::vector<int> inline_workers;  // workers whose thread could not be started
  helpers.reserve(static_cast<std::size_t>(std::max(workers - 1, 0)));
  for (int w = 1; w < workers; ++w) {
    try {
      helpers.emplace_back(run, w);
    } catch (const std::system_error&) {
      inline_workers.push_back(w);
    }
  }
  if (workers > 0) run(0);
  for (const int w : inline_workers) run(w);
  for (std::thread& h : helpers) h.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

int checkedThreads(int threads, const char* who) {
  if (threads < 1) {
    throw std::invalid_argument(std::string(who) + ": threads is " + std::to_string(threads) +
                                ", must be >= 1");
  }
  return threads;
}

}  // namespace utm
