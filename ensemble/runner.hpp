#pragma once
// Independent jobs run concurrently, with one result per job in job order. Domain-free: a job is
// a name and a function that returns its result as text (JSON, by convention) or throws.
//
// On one machine: `workers` jobs at a time on threads, each with idle cores / workers OpenMP threads
// (one thread per job and as many jobs as cores is the efficient default: a DEM test on one
// thread wastes nothing, and 2 threads on a loaded machine only wait). Under Open MPI (the
// process was started by mpirun with more than one rank): a work queue over the ranks; every rank
// builds the same job list (the same command line), rank 0 hands out job indices as ranks ask,
// runs jobs itself between messages, gathers the results and shares them with every rank (so all
// can take the same next decision). A job that throws is reported with its error and the others
// go on. Results do not depend on how the jobs were spread: each job is deterministic on its own.
//
//   EnsembleSession session(argc, argv);   // in main(): MPI_Init when under mpirun
//   auto outcomes = run_ensemble(jobs, {.workers = 0});
//   if (!is_root()) return;                 // every rank has the outcomes; only rank 0 writes
#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace gbmlab::ensemble {

struct Job {
  std::string name;
  std::function<std::string()> run;
};

struct JobOutcome {
  std::string name;
  bool ok = false;
  std::string result;  // the job's text when ok
  std::string error;   // its exception's message otherwise
  int rank = 0;        // where it ran
};

struct EnsembleDef {
  int workers = 0;                                 // jobs at a time on this machine; 0: the cores (local mode)
  const std::atomic<bool>* stop = nullptr;         // set: no new job starts (running ones see it themselves)
  std::function<void(const std::string&)> log;     // one line per job started or finished
};

std::vector<JobOutcome> run_ensemble(const std::vector<Job>& jobs, const EnsembleDef& def = {});

// MPI for the life of the process when it was started by mpirun (OMPI_COMM_WORLD_SIZE > 1);
// nothing otherwise.
class EnsembleSession {
public:
  EnsembleSession(int& argc, char**& argv);
  ~EnsembleSession();
  EnsembleSession(const EnsembleSession&) = delete;
  EnsembleSession& operator=(const EnsembleSession&) = delete;
};

int rank();        // 0 without MPI
int ranks();       // 1 without MPI
bool is_root();    // rank() == 0

}  // namespace gbmlab::ensemble
