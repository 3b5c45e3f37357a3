#include "ensemble/runner.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <future>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <mpi.h>
#include <omp.h>

#include "common/cores.hpp"

namespace gbmlab::ensemble {
namespace {

bool g_mpi = false;
int g_rank = 0, g_ranks = 1;

enum Tag : int { kReady = 1, kResult = 2, kJob = 3, kDone = 4 };

JobOutcome run_one(const Job& job, int threads) {
  omp_set_num_threads(threads);  // this thread's parallel regions only
  JobOutcome out{job.name, false, {}, {}, g_rank};
  try {
    out.result = job.run();
    out.ok = true;
  } catch (const std::exception& e) {
    out.error = e.what();
  } catch (...) {
    out.error = "unknown error";
  }
  return out;
}

void say(const EnsembleDef& def, const std::string& line) {
  if (def.log) def.log(line);
}

std::vector<JobOutcome> run_local(const std::vector<Job>& jobs, const EnsembleDef& def) {
  const int cores = std::max(1, omp_get_num_procs());
  const int workers = std::clamp(def.workers > 0 ? def.workers : cores, 1, static_cast<int>(std::max<std::size_t>(1, jobs.size())));
  const int threads = std::max(1, idle_cores(cores) / workers);
  std::vector<JobOutcome> out(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex log_mutex;
  auto worker = [&] {
    for (std::size_t k; (k = next++) < jobs.size();) {
      if (def.stop && def.stop->load()) {
        out[k] = {jobs[k].name, false, {}, "not started: interrupted", g_rank};
        continue;
      }
      {
        std::lock_guard lock(log_mutex);
        say(def, fmt::format("{}: started", jobs[k].name));
      }
      out[k] = run_one(jobs[k], threads);
      std::lock_guard lock(log_mutex);
      say(def, fmt::format("{}: {}", jobs[k].name, out[k].ok ? "finished" : "failed: " + out[k].error));
    }
  };
  if (workers == 1) {
    worker();
    return out;
  }
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return out;
}

// Rank 0: hands out job indices as ranks ask, runs jobs itself in a thread between messages (MPI
// stays on the main thread), gathers every result.
std::vector<JobOutcome> run_root(const std::vector<Job>& jobs, const EnsembleDef& def) {
  std::vector<JobOutcome> out(jobs.size());
  std::size_t next = 0;
  int workers_left = g_ranks - 1;
  std::optional<std::future<JobOutcome>> local;
  std::size_t local_index = 0;
  const int threads = std::max(1, omp_get_max_threads());
  auto stopped = [&] { return def.stop && def.stop->load(); };
  auto take = [&]() -> long { return next < jobs.size() && !stopped() ? static_cast<long>(next++) : -1; };
  while (local || workers_left > 0 || (next < jobs.size() && !stopped())) {
    if (!local) {
      if (const long k = take(); k >= 0) {
        local_index = static_cast<std::size_t>(k);
        say(def, fmt::format("{}: started on rank 0", jobs[local_index].name));
        local = std::async(std::launch::async, [&jobs, k, threads] { return run_one(jobs[static_cast<std::size_t>(k)], threads); });
      }
    }
    if (local && local->wait_for(std::chrono::milliseconds(0)) == std::future_status::ready) {
      out[local_index] = local->get();
      say(def, fmt::format("{}: {} on rank 0", out[local_index].name,
                           out[local_index].ok ? "finished" : "failed: " + out[local_index].error));
      local.reset();
    }
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    int size = 0;
    MPI_Get_count(&st, MPI_CHAR, &size);
    std::string msg(static_cast<std::size_t>(size), '\0');
    MPI_Recv(msg.data(), size, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kResult) {  // "index ok|text"
      const auto a = msg.find(' '), b = msg.find('|', a + 1);
      const auto k = std::stoul(msg.substr(0, a));
      const bool ok = msg.substr(a + 1, b - a - 1) == "1";
      out[k] = {jobs[k].name, ok, ok ? msg.substr(b + 1) : "", ok ? "" : msg.substr(b + 1), st.MPI_SOURCE};
      say(def, fmt::format("{}: {} on rank {}", jobs[k].name, ok ? "finished" : "failed: " + out[k].error, st.MPI_SOURCE));
    }
    const long k = take();
    MPI_Send(&k, 1, MPI_LONG, st.MPI_SOURCE, k >= 0 ? kJob : kDone, MPI_COMM_WORLD);
    if (k >= 0) say(def, fmt::format("{}: started on rank {}", jobs[static_cast<std::size_t>(k)].name, st.MPI_SOURCE));
    else --workers_left;
  }
  for (; next < jobs.size(); ++next) out[next] = {jobs[next].name, false, {}, "not started: interrupted", 0};
  return out;
}

void run_worker(const std::vector<Job>& jobs) {
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
  const int threads = std::max(1, omp_get_max_threads());
  while (true) {
    long k = -1;
    MPI_Status st;
    MPI_Recv(&k, 1, MPI_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kDone) return;
    const auto r = run_one(jobs[static_cast<std::size_t>(k)], threads);
    const auto msg = fmt::format("{} {}|{}", k, r.ok ? 1 : 0, r.ok ? r.result : r.error);
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
  }
}

}  // namespace

// Every rank gets the root's outcomes, so that all can decide the same next step (a calibration's
// next points). Text: for each outcome, ok, rank and the three strings with their lengths.
void share(std::vector<JobOutcome>& out, std::size_t n) {
  std::string bytes;
  if (g_rank == 0)
    for (const auto& o : out)
      bytes += fmt::format("{} {} {} {} {}\n", o.ok ? 1 : 0, o.rank, o.name.size(), o.result.size(), o.error.size()) + o.name +
               o.result + o.error;
  long size = static_cast<long>(bytes.size());
  MPI_Bcast(&size, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(size));
  MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  if (g_rank == 0) return;
  out.assign(n, {});
  std::size_t pos = 0;
  for (auto& o : out) {
    const auto eol = bytes.find('\n', pos);
    int ok = 0;
    std::size_t a = 0, b = 0, c = 0;
    std::sscanf(bytes.c_str() + pos, "%d %d %zu %zu %zu", &ok, &o.rank, &a, &b, &c);
    pos = eol + 1;
    o.ok = ok != 0, o.name = bytes.substr(pos, a), o.result = bytes.substr(pos + a, b), o.error = bytes.substr(pos + a + b, c);
    pos += a + b + c;
  }
}

std::vector<JobOutcome> run_ensemble(const std::vector<Job>& jobs, const EnsembleDef& def) {
  if (!g_mpi || g_ranks == 1) return run_local(jobs, def);
  std::vector<JobOutcome> out;
  if (g_rank == 0) out = run_root(jobs, def);
  else run_worker(jobs);
  share(out, jobs.size());
  return out;
}

EnsembleSession::EnsembleSession(int& argc, char**& argv) {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size || std::atoi(size) < 2) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_ranks);
}

EnsembleSession::~EnsembleSession() {
  if (g_mpi) MPI_Finalize();
}

int rank() { return g_rank; }
int ranks() { return g_ranks; }
bool is_root() { return g_rank == 0; }

}  // namespace gbmlab::ensemble
