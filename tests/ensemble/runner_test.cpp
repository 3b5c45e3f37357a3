// The ensemble runner on one machine: when no job is left to start, a worker's threads go to the
// jobs still running.
#include <doctest/doctest.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/cores.hpp"
#include "ensemble/runner.hpp"

using namespace gbmlab;

TEST_CASE("ensemble: the last job running takes the threads of the worker that found no job left") {
  auto threads_now = [] { return share_threads().value_or(0); };
  std::vector<ensemble::Job> jobs;
  for (int k = 0; k < 2; ++k) jobs.push_back({"short " + std::to_string(k), [&] { return std::to_string(threads_now()); }});
  // The third job waits (at most 10 s) until its share grows: the other worker, with nothing
  // left to start, gives its threads up.
  jobs.push_back({"long", [&] {
                    const int start = threads_now();
                    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
                    while (threads_now() == start && std::chrono::steady_clock::now() < until)
                      std::this_thread::sleep_for(std::chrono::milliseconds(1));
                    return std::to_string(start) + " " + std::to_string(threads_now());
                  }});
  const auto out = ensemble::run_ensemble(jobs, {.workers = 2});
  REQUIRE(out.size() == 3);
  for (const auto& o : out) REQUIRE(o.ok);
  const int base = std::stoi(out[0].result);
  CHECK(base >= 1);
  CHECK(std::stoi(out[1].result) == base);  // nobody had finished: the share at the start
  CHECK(out[2].result == std::to_string(base) + " " + std::to_string(2 * base));
  CHECK_FALSE(share_threads());  // only the runner's workers run under the share
}

TEST_CASE("ensemble: one worker runs every job in order under its share, then leaves none behind") {
  std::vector<ensemble::Job> jobs;
  std::vector<int> order;
  for (int k = 0; k < 3; ++k)
    jobs.push_back({std::to_string(k), [&, k] {
                      order.push_back(k);
                      return std::to_string(share_threads().value_or(0));
                    }});
  jobs.push_back({"fails", []() -> std::string { throw std::runtime_error("bad member"); }});
  const auto out = ensemble::run_ensemble(jobs, {.workers = 1});
  CHECK(order == std::vector<int>{0, 1, 2});
  for (int k = 0; k < 3; ++k) CHECK(std::stoi(out[static_cast<std::size_t>(k)].result) >= 1);
  CHECK_FALSE(out[3].ok);
  CHECK(out[3].error == "bad member");
  CHECK_FALSE(share_threads());
}
