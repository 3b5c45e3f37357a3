// The ensemble runner on one machine: every job runs once, a failed member is reported with its
// error and does not stop the others.
#include <doctest/doctest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "ensemble/runner.hpp"

using namespace gbmlab;

TEST_CASE("ensemble: one worker runs every job in order, a failed member is reported and the rest still run") {
  std::vector<ensemble::Job> jobs;
  std::vector<int> order;
  for (int k = 0; k < 3; ++k)
    jobs.push_back({std::to_string(k), [&, k] {
                      order.push_back(k);
                      return "result " + std::to_string(k);
                    }});
  jobs.insert(jobs.begin() + 1, {"fails", []() -> std::string { throw std::runtime_error("bad member"); }});
  const auto out = ensemble::run_ensemble(jobs, {.workers = 1});
  REQUIRE(out.size() == 4);
  CHECK(order == std::vector<int>{0, 1, 2});
  CHECK(out[0].result == "result 0");
  CHECK_FALSE(out[1].ok);
  CHECK(out[1].error == "bad member");
  CHECK(out[3].ok);
  CHECK(out[3].result == "result 2");
}

TEST_CASE("ensemble: two workers run each job exactly once, results in the jobs' order") {
  std::vector<ensemble::Job> jobs;
  std::atomic<int> calls{0};
  for (int k = 0; k < 9; ++k)
    jobs.push_back({std::to_string(k), [&, k] {
                      ++calls;
                      return std::to_string(k * k);
                    }});
  const auto out = ensemble::run_ensemble(jobs, {.workers = 2});
  CHECK(calls.load() == 9);
  REQUIRE(out.size() == 9);
  for (int k = 0; k < 9; ++k) {
    CHECK(out[static_cast<std::size_t>(k)].ok);
    CHECK(out[static_cast<std::size_t>(k)].name == std::to_string(k));
    CHECK(out[static_cast<std::size_t>(k)].result == std::to_string(k * k));
  }
}
