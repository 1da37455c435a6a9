#include "bench/engine/isolated_run.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "io/write_fd.hpp"

namespace seatbench::bench {

namespace {

// what the child sends first
enum class Reply : char { kOutput = 'O', kControllerError = 'C', kError = 'E' };

template <class T>
void Put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void PutText(std::string& out, const std::string& s) {
  Put(out, static_cast<std::uint64_t>(s.size()));
  out += s;
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T Get() {
    T v;
    Need(sizeof v);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string Text() {
    const auto n = Get<std::uint64_t>();
    Need(n);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  void Doubles(std::vector<double>& v) {
    const auto n = Get<std::uint64_t>();
    Need(n * sizeof(double));
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(double));
    at_ += n * sizeof(double);
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void Need(std::size_t n) const {
    if (bytes_.size() - at_ < n) throw std::runtime_error("an isolated run's output was cut short");
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

void WriteAllOrExit(int fd, const std::string& bytes) {
  if (io::WriteFully(fd, bytes) != 0) ::_exit(3);
}

}  // namespace

std::string EncodeRunOutput(const RunOutput& out) {
  std::string b;
  Put(b, static_cast<int>(out.status));
  Put(b, out.failure);
  Put(b, out.timing);
  Put(b, out.inverse_calls);
  Put(b, out.inverse_fallbacks);
  Put(b, static_cast<char>(out.stopped ? 1 : 0));
  Put(b, out.rk4_steps);
  PutText(b, out.message);
  for (const SeriesColumn& c : kSeriesColumns) {
    const std::vector<double>& v = out.series.*c.member;
    Put(b, static_cast<std::uint64_t>(v.size()));
    b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  return b;
}

RunOutput DecodeRunOutput(std::string_view bytes) {
  Reader r(bytes);
  RunOutput out;
  out.status = static_cast<RunStatus>(r.Get<int>());
  out.failure = r.Get<RunFailure>();
  out.timing = r.Get<RunTiming>();
  out.inverse_calls = r.Get<std::int64_t>();
  out.inverse_fallbacks = r.Get<std::int64_t>();
  out.stopped = r.Get<char>() != 0;
  out.rk4_steps = r.Get<std::int64_t>();
  out.message = r.Text();
  for (const SeriesColumn& c : kSeriesColumns) r.Doubles(out.series.*c.member);
  if (!r.done()) throw std::runtime_error("an isolated run's output is longer than a run's");
  return out;
}

RunOutput SimulateIsolated(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
                           SeriesLog log, const std::atomic<int>* stop, const std::string& law) {
  // the law's locks first (a Python law waits for the GIL here), then the pipe, the fork and the
  // parent's close of the pipe's write end under one mutex: a child another thread forks in
  // between would hold this pipe's write end too, and this run's parent would see no end of its
  // output until that other child ended
  static std::mutex forking;
  controller.BeforeFork();
  int fds[2];
  pid_t pid = -1;
  int fork_error = 0;
  {
    const std::lock_guard<std::mutex> one_at_a_time(forking);
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      fork_error = errno;
      controller.AfterForkInParent();
      throw std::runtime_error(std::string("isolated run: cannot make a pipe for a run (") + std::strerror(fork_error) + ")");
    }
    pid = ::fork();
    fork_error = errno;
    if (pid != 0) ::close(fds[1]);
  }
  if (pid != 0) controller.AfterForkInParent();
  if (pid < 0) {
    ::close(fds[0]);
    throw std::runtime_error(std::string("isolated run: cannot start a process for a run (") + std::strerror(fork_error) +
                             ")");
  }
  if (pid == 0) {
    // the child: one run, its output, and _exit (no destructor or atexit handler of the job runs here)
    controller.AfterForkInChild();
    ::close(fds[0]);
    std::string reply(1, static_cast<char>(Reply::kOutput));
    try {
      reply += EncodeRunOutput(Simulate(spec, controller, road, log, stop));
    } catch (const ControllerError& e) {
      reply = std::string(1, static_cast<char>(Reply::kControllerError)) + e.what();
    } catch (const std::exception& e) {
      reply = std::string(1, static_cast<char>(Reply::kError)) + e.what();
    } catch (...) {
      reply = std::string(1, static_cast<char>(Reply::kError)) + "controller '" + law + "': an exception that is not a std::exception";
    }
    // its length first, so that the parent reads it into one buffer
    std::string length;
    Put(length, static_cast<std::uint64_t>(reply.size()));
    WriteAllOrExit(fds[1], length);
    WriteAllOrExit(fds[1], reply);
    ::_exit(0);
  }
  // a wide pipe: a run's series (megabytes) in few reads (best effort)
  ::fcntl(fds[0], F_SETPIPE_SZ, 1 << 20);
  std::string bytes;
  std::uint64_t expected = 0;
  std::size_t got = 0;
  bool sized = false;
  for (;;) {
    char* into = sized ? bytes.data() + got : reinterpret_cast<char*>(&expected) + got;
    const std::size_t want = sized ? bytes.size() - got : sizeof expected - got;
    if (want == 0) break;
    const ssize_t n = ::read(fds[0], into, want);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
    if (!sized && got == sizeof expected) {
      sized = true;
      got = 0;
      // a length no run's output reaches is a broken child
      if (expected > (std::uint64_t{1} << 36)) break;
      bytes.resize(static_cast<std::size_t>(expected));
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!sized || got != bytes.size()) bytes.clear();
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0 && !bytes.empty();
  if (clean && bytes[0] == static_cast<char>(Reply::kOutput)) return DecodeRunOutput(std::string_view(bytes).substr(1));
  if (clean && bytes[0] == static_cast<char>(Reply::kControllerError)) throw ControllerError(bytes.substr(1));
  if (clean && bytes[0] == static_cast<char>(Reply::kError)) throw std::runtime_error(bytes.substr(1));
  RunOutput crashed;
  crashed.status = RunStatus::kDiverged;
  crashed.failure.time_s = std::nan("");
  crashed.failure.state.fill(std::nan(""));
  crashed.message = "crashed: the process of controller '" + law + "' (isolated) " +
                    (WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                                               ::strsignal(WTERMSIG(status)) + ")"
                                         : "exited with status " + std::to_string(WEXITSTATUS(status))) +
                    " before the run ended; the job went on without it";
  return crashed;
}

}  // namespace seatbench::bench
