#include "mpi_run.h"

#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "mpi_on_demand.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/threads.h"
#include "vbi/simulation/task_io.h"

namespace vbi::cli::mpi {

namespace fs = std::filesystem;
using simulation::RealisationResult;
using simulation::StudySpec;
using simulation::StudyTask;

namespace {

// Message tags. Rank 0 -> worker: kConfig (the mode cache folder, once), kTask (a task
// index as int64, -1 = stop). Worker -> rank 0: kResult ('R' or 'E', the task index as
// 8 bytes, then the encoded result or the error message).
constexpr int kConfig = 1, kTask = 2, kResult = 3;
// Tasks a worker holds at once: the one it solves and the next, so that it never waits
// for rank 0 between two tasks.
constexpr int kPrefetch = 2;
// Prepared cases a worker keeps (assembled bridge, modes): enough for the cases in flight,
// few enough that a 77-case sweep does not hold every bridge on every rank.
constexpr std::size_t kPreparedKept = 4;

// What rank 0 prints when mpirun stops it (SIGTERM: another rank died or the job was
// cancelled): the tasks that were out at the time. A signal handler can reach nothing
// but process-wide storage; this holds a diagnostic text only, no model state.
char g_inflight[8192];
std::atomic<std::size_t> g_inflight_len{0};

extern "C" void on_stop_signal(int sig) {
  static const char head[] =
      "vbi: rank 0 was stopped (mpirun stops every rank when one dies); no results were "
      "written. Tasks in flight:\n";
  [[maybe_unused]] auto a = ::write(2, head, sizeof head - 1);
  [[maybe_unused]] auto b = ::write(2, g_inflight, g_inflight_len.load());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void set_inflight(const std::string& text) {
  g_inflight_len = 0;
  const std::size_t n = std::min(text.size(), sizeof g_inflight);
  std::memcpy(g_inflight, text.data(), n);
  g_inflight_len = n;
}

std::string task_name(const StudySpec& study, const std::vector<StudyTask>& tasks, std::size_t t) {
  return fmt::format("task {} (case {}, realisation {})", t, study.cases[tasks[t].case_index].name,
                     tasks[t].realisation);
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw Error(fmt::format("MPI: {} failed (error {})", what, rc));
}

void send_task(int rank, std::int64_t t) {
  check(MPI_Send(&t, 1, type_int64(), rank, kTask, comm_world()), "MPI_Send");
}

// Test hook (docs/sweeps-and-clusters.md): VBI_MPI_FAULT=fail:T makes task T throw,
// kill:T makes the rank solving it die, so that the tests can check what a failed task
// and a dead rank leave behind. Read only in MPI runs.
void inject_fault(std::int64_t t) {
  const char* f = std::getenv("VBI_MPI_FAULT");
  if (f == nullptr) return;
  const std::string s = f;
  const auto colon = s.find(':');
  if (colon == std::string::npos || std::to_string(t) != s.substr(colon + 1)) return;
  if (s.substr(0, colon) == "kill") std::raise(SIGKILL);
  if (s.substr(0, colon) == "fail") throw Error("injected failure (VBI_MPI_FAULT)");
}

}  // namespace

bool launched_by_mpi() {
  for (const char* v : {"Ocomm_world()_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

Session::Session() {
  int provided = 0;
  // Rank 0 solves tasks in a second thread while its main thread alone talks MPI.
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MPI_Comm_rank(comm_world(), &rank_);
  MPI_Comm_size(comm_world(), &size_);
}

Session::~Session() { MPI_Finalize(); }

void Session::release_workers() {
  if (released_ || rank_ != 0) return;
  released_ = true;
  for (int w = 1; w < size_; ++w) send_task(w, -1);
}

simulation::TaskExecutor Session::master(const StudySpec& study, fs::path cache_dir) {
  return [this, &study, cache_dir](const std::vector<StudyTask>& tasks,
                                   const simulation::RunTaskFn& run_task,
                                   std::vector<RealisationResult>& results) {
    released_ = true;  // from here on the workers are stopped below, whatever happens
    const std::string dir = cache_dir.string();
    for (int w = 1; w < size_; ++w)
      check(
          MPI_Send(dir.data(), static_cast<int>(dir.size()), type_char(), w, kConfig, comm_world()),
          "MPI_Send");
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);

    struct Failure {
      std::size_t task;
      int rank;
      std::string message;
    };
    std::mutex mutex;  // guards `taken`, `first_free`, `remaining` and `failure`
    std::vector<char> taken(tasks.size(), 0);
    std::size_t first_free = 0, remaining = tasks.size();
    std::optional<Failure> failure;
    // The next task: the lowest one not handed out, or, for a worker, the lowest one of a
    // case it still holds prepared (`warm`), so that it does not re-read a bridge's modes
    // (225 MB for the arch) for every task of a realisation-major list. The order tasks
    // are solved in does not change the results: they are stored by index.
    auto take = [&](const std::deque<std::size_t>* warm) -> std::optional<std::size_t> {
      std::lock_guard<std::mutex> lock(mutex);
      if (failure || remaining == 0) return std::nullopt;
      while (taken[first_free]) ++first_free;
      std::size_t pick = first_free;
      if (warm != nullptr && !warm->empty())
        for (std::size_t t = first_free; t < tasks.size(); ++t)
          if (!taken[t] &&
              std::find(warm->begin(), warm->end(), tasks[t].case_index) != warm->end()) {
            pick = t;
            break;
          }
      taken[pick] = 1;
      --remaining;
      return pick;
    };
    auto fail = [&](std::size_t t, int rank, std::string message) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = Failure{t, rank, std::move(message)};
    };

    // Rank 0's own share, solved beside the dispatching.
    std::atomic<bool> local_done{false};
    std::atomic<long> local_task{-1};
    std::thread local([&] {
      while (auto t = take(nullptr)) {
        local_task = static_cast<long>(*t);
        try {
          inject_fault(static_cast<std::int64_t>(*t));
          results[*t] = run_task(*t);
        } catch (const std::exception& e) {
          fail(*t, 0, e.what());
        }
      }
      local_task = -1;
      local_done = true;
    });

    std::vector<std::deque<std::size_t>> out(static_cast<std::size_t>(size_));
    std::vector<bool> stopped(static_cast<std::size_t>(size_), false);
    stopped[0] = true;
    long shown_local = -2;
    auto show = [&] {
      std::string text;
      shown_local = local_task.load();
      if (shown_local >= 0)
        text += fmt::format("  rank 0: {}\n",
                            task_name(study, tasks, static_cast<std::size_t>(shown_local)));
      for (int w = 1; w < size_; ++w)
        for (std::size_t t : out[static_cast<std::size_t>(w)])
          text += fmt::format("  rank {}: {}\n", w, task_name(study, tasks, t));
      set_inflight(text);
    };
    // Each worker's prepared cases as it will hold them, least recently used first: the
    // worker's own cache (serve) sees the tasks in the order they are sent here.
    std::vector<std::deque<std::size_t>> warm(static_cast<std::size_t>(size_));
    auto feed = [&](int w) {
      auto& q = out[static_cast<std::size_t>(w)];
      auto& cases = warm[static_cast<std::size_t>(w)];
      while (static_cast<int>(q.size()) < kPrefetch) {
        auto t = take(&cases);
        if (!t) break;
        send_task(w, static_cast<std::int64_t>(*t));
        q.push_back(*t);
        const std::size_t c = tasks[*t].case_index;
        if (auto it = std::find(cases.begin(), cases.end(), c); it != cases.end())
          cases.erase(it);
        else if (cases.size() >= kPreparedKept)
          cases.pop_front();
        cases.push_back(c);
      }
      if (q.empty() && !stopped[static_cast<std::size_t>(w)]) {
        send_task(w, -1);
        stopped[static_cast<std::size_t>(w)] = true;
      }
    };
    for (int w = 1; w < size_; ++w) feed(w);
    show();
    auto busy = [&] {
      for (bool s : stopped)
        if (!s) return true;
      return !local_done.load();
    };
    while (busy()) {
      if (local_task.load() != shown_local) show();
      int flag = 0;
      MPI_Status st;
      check(MPI_Iprobe(MPI_ANY_SOURCE, kResult, comm_world(), &flag, &st), "MPI_Iprobe");
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      int n = 0;
      MPI_Get_count(&st, type_byte(), &n);
      std::string buf(static_cast<std::size_t>(n), '\0');
      const int w = st.MPI_SOURCE;
      check(MPI_Recv(buf.data(), n, type_byte(), w, kResult, comm_world(), MPI_STATUS_IGNORE),
            "MPI_Recv");
      auto& q = out[static_cast<std::size_t>(w)];
      std::uint64_t t = 0;
      if (buf.size() < 9 || q.empty()) {
        fail(q.empty() ? 0 : q.front(), w, "malformed reply");
      } else {
        std::memcpy(&t, buf.data() + 1, 8);
        q.erase(std::remove(q.begin(), q.end(), static_cast<std::size_t>(t)), q.end());
        if (buf[0] == 'R') {
          try {
            results[t] =
                simulation::decode_result(buf.substr(9), fmt::format("the result from rank {}", w));
          } catch (const std::exception& e) {
            fail(t, w, e.what());
          }
        } else {
          fail(t, w, buf.substr(9));
        }
      }
      feed(w);
      show();
    }
    local.join();
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
    if (failure)
      throw Error(fmt::format("{} failed on rank {}: {}", task_name(study, tasks, failure->task),
                              failure->rank, failure->message));
  };
}

void Session::serve(const StudySpec& study, const simulation::StudyOptions& options) {
  use_single_threaded_blas();
  MPI_Status st;
  check(MPI_Probe(0, MPI_ANY_TAG, comm_world(), &st), "MPI_Probe");
  if (st.MPI_TAG == kTask) {  // released before any task: rank 0 failed early
    std::int64_t v = 0;
    MPI_Recv(&v, 1, type_int64(), 0, kTask, comm_world(), MPI_STATUS_IGNORE);
    return;
  }
  int n = 0;
  MPI_Get_count(&st, type_char(), &n);
  std::string dir(static_cast<std::size_t>(n), '\0');
  MPI_Recv(dir.data(), n, type_char(), 0, kConfig, comm_world(), MPI_STATUS_IGNORE);
  simulation::StudyOptions o = options;
  o.mode_cache = dir;
  const auto tasks = simulation::study_tasks(study, o);
  struct Prepared {
    std::shared_ptr<const simulation::CaseSpec> spec;  // PreparedCase refers to it
    std::unique_ptr<simulation::PreparedCase> prepared;
  };
  std::map<std::size_t, Prepared> prepared;
  std::deque<std::size_t> recent;  // least recently used first
  for (;;) {
    std::int64_t t = -1;
    check(MPI_Recv(&t, 1, type_int64(), 0, kTask, comm_world(), MPI_STATUS_IGNORE), "MPI_Recv");
    if (t < 0) break;
    std::string reply(9, '\0');
    std::memcpy(reply.data() + 1, &t, 8);
    try {
      inject_fault(t);
      const auto& task = tasks.at(static_cast<std::size_t>(t));
      auto it = prepared.find(task.case_index);
      if (it == prepared.end()) {
        if (prepared.size() >= kPreparedKept) {
          prepared.erase(recent.front());
          recent.pop_front();
        }
        Prepared p;
        p.spec = std::make_shared<simulation::CaseSpec>(
            simulation::effective_case(study.cases[task.case_index], o));
        p.prepared = std::make_unique<simulation::PreparedCase>(*p.spec, o.mode_cache);
        it = prepared.emplace(task.case_index, std::move(p)).first;
      } else {
        recent.erase(std::find(recent.begin(), recent.end(), task.case_index));
      }
      recent.push_back(task.case_index);
      reply[0] = 'R';
      reply += simulation::encode_result(
          simulation::run_study_task(*it->second.prepared, task.realisation, o));
    } catch (const std::exception& e) {
      reply.resize(9);
      reply[0] = 'E';
      reply += e.what();
    }
    check(MPI_Send(reply.data(), static_cast<int>(reply.size()), type_byte(), 0, kResult,
                   comm_world()),
          "MPI_Send");
  }
}

}  // namespace vbi::cli::mpi
