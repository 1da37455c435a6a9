// The real-time loop (bench/realtime/realtime.hpp): pacing, misses and what the plant does
// with a late command, the plant link against its reference peer, and what the loop says
// when the machine refuses real-time scheduling.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <atomic>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/realtime/protocol.hpp"
#include "bench/realtime/realtime.hpp"
#include "tests/bench/cli_runner.hpp"
#include "tests/sanitizer.hpp"


namespace seatbench::bench {
namespace {

using controllers::ActuationLayer;

// a voltage law whose command changes every sample (a held one shows), slow on chosen steps
class RampLaw final : public controllers::CopyableController<RampLaw> {
 public:
  explicit RampLaw(std::vector<std::int64_t> slow_steps = {}, std::int64_t slow_ns = 0)
      : slow_steps_(std::move(slow_steps)), slow_ns_(slow_ns) {}
  std::string_view name() const override { return "ramp"; }
  plant::Json Params() const override { return plant::Json::object(); }

 private:
  controllers::Command DoStep(const controllers::Observation&) noexcept override {
    if (std::find(slow_steps_.begin(), slow_steps_.end(), k_) != slow_steps_.end()) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(slow_ns_);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
    controllers::Command c;
    c.force_based = false;
    c.voltage_v = 0.01 * static_cast<double>(k_ % 200);
    ++k_;
    return c;
  }
  void DoReset() override { k_ = 0; }
  std::vector<std::int64_t> slow_steps_;
  std::int64_t slow_ns_;
  std::int64_t k_ = 0;
};

struct Plant {
  Config config;
  RunSpec spec;
  scenarios::RoadProfile road;
};

Plant MakePlant(double duration_s, ActuationLayer layer = ActuationLayer::kMr) {
  Plant p;
  p.config.spec.sim.duration_s = duration_s;
  p.config.spec.sim.settle_s = 0.05;
  ScenarioRun run = MakeScenarioRun(p.config, "paper_road", layer);
  p.spec = run.spec;
  p.road = std::move(run.road);
  return p;
}

RealtimeOptions Paced(std::int64_t period_ns) {
  RealtimeOptions o;
  o.period_ns = period_ns;
  o.rt.lock_memory = false;
  return o;
}

// the first sample at which two logs differ in any signal's bits (the common length when none)
std::size_t FirstDifference(const Series& a, const Series& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (const SeriesColumn& c : kSeriesColumns) {
      const auto& x = a.*c.member;
      const auto& y = b.*c.member;
      if (x.empty() || y.empty()) continue;
      if (std::bit_cast<std::uint64_t>(x[k]) != std::bit_cast<std::uint64_t>(y[k])) return k;
    }
  }
  return n;
}

TEST_CASE("the paced loop keeps its period and, without a miss, is the simulated run bit for bit") {
  const Plant p = MakePlant(2.0);
  auto law = p.config.MakeController("backstepping_smc");
  const RealtimeOutput rt = RunRealtime(p.spec, *law, p.road, Paced(1'000'000));
  const RunOutput ref = Simulate(p.spec, *law, p.road);
  REQUIRE(rt.deadlines.cycles == 2000);
  // absolute deadlines: the mean period is the set one however late single cycles wake
  CHECK(rt.deadlines.mean_period_s == Approx(1e-3).epsilon(0.01));
  CHECK(rt.deadlines.response.max_s >= rt.deadlines.response.p999_s);
  CHECK(rt.deadlines.response.p999_s >= rt.deadlines.response.p99_s);
  std::int64_t histogram = 0;
  for (const auto c : rt.deadlines.histogram) histogram += c;
  CHECK(histogram == 2000);
  REQUIRE(rt.run.series.size() == ref.series.size());
  // a late command is not applied: up to the first late cycle (all of it, without one) the run
  // is Simulate's
  std::size_t first_late = rt.cycles.size();
  for (std::size_t k = 1; k < rt.cycles.size(); ++k) {
    if (rt.cycles[k].ready_ns - rt.cycles[k].release_ns > 1'000'000) {
      first_late = k;
      break;
    }
  }
  INFO("commands held: " << rt.held_commands << ", the first late cycle " << first_late);
  CHECK((rt.held_commands == 0) == (first_late == rt.cycles.size()));
  const std::size_t first_difference = FirstDifference(rt.run.series, ref.series);
  if (first_late == rt.cycles.size()) {
    CHECK(first_difference == ref.series.size());
  } else {
    CHECK(first_difference >= first_late);
  }
}

TEST_CASE("a slow controller's late commands are counted as misses and the plant holds the last one") {
  const Plant p = MakePlant(0.3);
  // 2.5 periods: the cycle misses, and the next starts 1.5 periods late and misses too
  RampLaw law({50, 200}, 2'500'000);
  const RealtimeOutput rt = RunRealtime(p.spec, law, p.road, Paced(1'000'000));
  REQUIRE(rt.cycles.size() == 300);
  std::vector<bool> late(300, false);
  std::int64_t misses = 0;
  for (std::size_t k = 0; k < 300; ++k) {
    late[k] = rt.cycles[k].ready_ns - rt.cycles[k].release_ns > 1'000'000;
    misses += late[k] ? 1 : 0;
  }
  CHECK(rt.deadlines.misses == misses);
  for (const std::size_t k : {50, 51, 200, 201}) CHECK(late[k]);
  CHECK(rt.deadlines.longest_miss_run >= 2);
  CHECK(rt.deadlines.overruns >= 2);
  CHECK(rt.held_commands == misses - (late[0] ? 1 : 0));  // cycle 0's command always applies
  // each late cycle's sample holds the command before it; every other one is the law's own
  const auto& v = rt.run.series.voltage_v;
  for (std::size_t k = 1; k < 300; ++k) {
    INFO("sample " << k << (late[k] ? " (late)" : ""));
    CHECK(v[k] == (late[k] ? v[k - 1] : 0.01 * static_cast<double>(k % 200)));
  }
}

// the reference peer on a thread of this process; stopped when the test is done with it
struct Server {
  std::atomic<int> stop{0};
  std::future<std::vector<PlantSession>> sessions;
  int bound = 0;
  Server(const Plant& p, PlantServerOptions o) {
    o.listen = {"127.0.0.1", 0};
    o.sessions = 1;
    o.stop = &stop;
    auto port = std::make_shared<std::promise<int>>();
    auto ready = port->get_future();
    o.on_listening = [port](int at) { port->set_value(at); };
    sessions = std::async(std::launch::async, [&p, o, port] {
      try {
        return RunPlantServer(p.spec, p.road, o);
      } catch (...) {
        try {
          port->set_exception(std::current_exception());  // not listening yet
        } catch (const std::future_error&) {
        }
        throw;
      }
    });
    bound = ready.get();
  }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  ~Server() {
    stop = 1;
    if (sessions.valid()) sessions.wait();
  }
};

RealtimeOptions External(int port) {
  RealtimeOptions o = Paced(1'000'000);
  o.plant = link::Endpoint{"127.0.0.1", port};
  return o;
}

TEST_CASE("a loop closed through plant-server over loopback is the simulated run bit for bit") {
  for (const auto layer : {ActuationLayer::kMr, ActuationLayer::kIdealActive, ActuationLayer::kHil}) {
    DYNAMIC_SECTION("layer " << static_cast<int>(layer)) {
      const Plant p = MakePlant(0.3, layer);
      PlantServerOptions so;
      so.timeout_periods = 1e4;  // no command is ever late: the plant waits for each
      so.idle_timeout_s = 30.0;
      Server server(p, so);
      auto law = p.config.MakeController("backstepping_smc");
      const RealtimeOutput rt = RunRealtime(p.spec, *law, p.road, External(server.bound));
      const std::vector<PlantSession> s = server.sessions.get();
      const RunOutput ref = Simulate(p.spec, *law, p.road);
      REQUIRE(s.size() == 1);
      CHECK(s[0].ended == "run complete");
      CHECK(s[0].commands_missed == 0);
      REQUIRE(rt.link);
      CHECK(rt.link->commands_missed_by_plant == 0);
      CHECK(rt.link->rows_filled == 0);
      CHECK(rt.link->measurements == 301);  // samples 0 ... 299 and the final one
      CHECK(rt.link->round_trip.p50_s > 0.0);
      REQUIRE(rt.run.series.size() == ref.series.size());
      CHECK(FirstDifference(rt.run.series, ref.series) == ref.series.size());
      const Metrics a = ComputeRunMetrics(rt.run, p.spec.sim, p.spec.damper.phi_max_v);
      const Metrics b = ComputeRunMetrics(ref, p.spec.sim, p.spec.damper.phi_max_v);
      CHECK(a == b);
    }
  }
}

TEST_CASE("a lost command is counted by the plant, which holds the last one") {
  const Plant p = MakePlant(0.3);
  PlantServerOptions so;
  so.timeout_periods = 200.0;  // 0.2 s: only the dropped command is ever that late
  so.drop_commands = {100};
  Server server(p, so);
  RampLaw law;
  const RealtimeOutput rt = RunRealtime(p.spec, law, p.road, External(server.bound));
  const std::vector<PlantSession> s = server.sessions.get();
  REQUIRE(s.size() == 1);
  CHECK(s[0].commands_missed >= 1);  // 1 but for a stall of the test of over 0.2 s
  REQUIRE(rt.link);
  CHECK(rt.link->commands_missed_by_plant == s[0].commands_missed);
  const auto& v = rt.run.series.voltage_v;
  REQUIRE(v.size() == 300);
  CHECK(v[99] == 0.99);
  CHECK(v[100] == v[99]);  // held: the row is what the plant applied
  // the plant waited for command 100 and took the law's next, its 101st
  CHECK(v[101] == 1.01);
  const RunOutput ref = Simulate(p.spec, law, p.road);
  CHECK(FirstDifference(rt.run.series, ref.series) >= 100);
}

TEST_CASE("a lost measurement leaves a starved cycle, a held command and one row filled") {
  const Plant p = MakePlant(0.3);
  PlantServerOptions so;
  so.timeout_periods = 200.0;
  so.drop_measurements = {50};
  Server server(p, so);
  RampLaw law;
  const RealtimeOutput rt = RunRealtime(p.spec, law, p.road, External(server.bound));
  const std::vector<PlantSession> s = server.sessions.get();
  REQUIRE(rt.link);
  CHECK(rt.link->rows_filled == 1);  // row 49 travelled with measurement 50
  CHECK(rt.link->starved_cycles >= 1);
  CHECK(s[0].commands_missed >= 1);  // no command 50: the plant held 49's
  const auto& v = rt.run.series.voltage_v;
  CHECK(v[49] == v[48]);  // filled from the row before
  CHECK(v[50] == 0.49);   // the plant held command 49
}

TEST_CASE("a hello the plant's run does not match is rejected with both sides' figures") {
  const Plant p = MakePlant(0.3);
  Server server(p, {});
  const Plant other = MakePlant(0.2);
  RampLaw law;
  CHECK_THROWS_WITH(RunRealtime(other.spec, law, other.road, External(server.bound)),
                    Catch::Contains("runs 300 control samples, this run 200") &&
                        Catch::Contains("--seed and --duration"));
  // another plant: the fingerprints differ
  PlantServerOptions with_id;
  with_id.plant_id = 0x1234;
  Server checked(p, with_id);
  RealtimeOptions wrong = External(checked.bound);
  wrong.plant_id = 0x5678;
  CHECK_THROWS_WITH(RunRealtime(p.spec, law, p.road, wrong),
                    Catch::Contains("runs another plant (fingerprint 1234, this run expects 5678"));
  // a rejected hello is no session; let the server end on a good one
  RampLaw again;
  RunRealtime(p.spec, again, p.road, External(server.bound));
  CHECK(server.sessions.get().size() == 1);
}

TEST_CASE("plant-server stops on a malformed command, naming the field") {
  const Plant p = MakePlant(0.3);
  PlantServerOptions so;
  so.timeout_periods = 1e4;
  Server server(p, so);
  link::UdpSocket controller;
  controller.Bind({"127.0.0.1", 0});
  controller.SetPeer(link::Endpoint{"127.0.0.1", server.bound});
  link::Buffer b{};
  // a stray datagram between sessions is ignored
  const std::string stray = "not a seatbench datagram";
  REQUIRE(controller.Send({reinterpret_cast<const unsigned char*>(stray.data()), stray.size()}));
  REQUIRE(controller.Send({b.data(), link::Encode(link::Hello{p.spec.sim.dt_ctrl_s, 300, 1000}, b)}));
  link::RxBuffer rx{};
  const auto m0 = controller.Receive(rx, MonotonicNs() + 5'000'000'000);
  REQUIRE(m0);
  REQUIRE(link::Check({rx.data(), m0->bytes}) == link::Type::kMeasurement);
  link::Command c;
  c.seq = 0;
  const std::size_t n = link::Encode(c, b);
  b[16] = 3;  // drives_damper 3
  REQUIRE(controller.Send({b.data(), n}));
  CHECK_THROWS_WITH(server.sessions.get(), Catch::Contains("command datagram 0: field 'drives_damper' is 3 (0 or 1)"));
}

TEST_CASE("plant-server ignores a hello that asks for an absurd period, and ends a session when idle or stopped") {
  const Plant p = MakePlant(0.3);
  const auto seconds_since = [](std::int64_t t0) { return static_cast<double>(MonotonicNs() - t0) * 1e-9; };
  auto lines = std::make_shared<std::vector<std::string>>();
  auto lines_mutex = std::make_shared<std::mutex>();
  PlantServerOptions so;
  so.timeout_periods = 1e6;  // with a 1 s period, the longest a command may be waited for (capped at 1000 s)
  so.idle_timeout_s = 0.3;
  so.log = [lines, lines_mutex](const std::string& line) {
    const std::lock_guard lock(*lines_mutex);
    lines->push_back(line);
  };
  link::Buffer b{};
  link::RxBuffer rx{};
  {
    Server server(p, so);
    link::UdpSocket controller;
    controller.Bind({"127.0.0.1", 0});
    controller.SetPeer(link::Endpoint{"127.0.0.1", server.bound});
    // 2^32 - 1 us (71 minutes) per period: not a session, said and dropped
    REQUIRE(controller.Send({b.data(), link::Encode(link::Hello{p.spec.sim.dt_ctrl_s, 300, 0xFFFFFFFFu}, b)}));
    const std::int64_t t0 = MonotonicNs();
    bool said = false;
    while (!said && seconds_since(t0) < 5.0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const std::lock_guard lock(*lines_mutex);
      for (const auto& l : *lines) said = said || l.find("field 'period_us' is 4294967295, outside 10 ... 1000000") != std::string::npos;
    }
    CHECK(said);
    // a session at the longest period: the controller goes silent after the first measurement,
    // and the idle timeout ends it, not the 1000 s command timeout
    REQUIRE(controller.Send({b.data(), link::Encode(link::Hello{p.spec.sim.dt_ctrl_s, 300, 1'000'000}, b)}));
    REQUIRE(controller.Receive(rx, MonotonicNs() + 5'000'000'000));
    const std::int64_t t1 = MonotonicNs();
    const std::vector<PlantSession> sessions = server.sessions.get();
    CHECK(seconds_since(t1) < 3.0);
    REQUIRE(sessions.size() == 1);
    CHECK(sessions[0].ended == "nothing from the controller for 0.3 s");
  }
  // a signal (the stop flag) ends a session waiting for a command at once
  so.idle_timeout_s = 3600.0;
  Server server(p, so);
  link::UdpSocket controller;
  controller.Bind({"127.0.0.1", 0});
  controller.SetPeer(link::Endpoint{"127.0.0.1", server.bound});
  REQUIRE(controller.Send({b.data(), link::Encode(link::Hello{p.spec.sim.dt_ctrl_s, 300, 1'000'000}, b)}));
  REQUIRE(controller.Receive(rx, MonotonicNs() + 5'000'000'000));
  const std::int64_t t2 = MonotonicNs();
  server.stop = 1;
  const std::vector<PlantSession> sessions = server.sessions.get();
  CHECK(seconds_since(t2) < 1.0);
  REQUIRE(sessions.size() == 1);
  CHECK(sessions[0].ended == "interrupted");
}

TEST_CASE("refused real-time privileges are said, once each, and the loop runs at normal priority") {
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // an unprivileged process: no real-time priority and no locked memory allowed
    const rlimit zero{0, 0};
    setrlimit(RLIMIT_RTPRIO, &zero);
    setrlimit(RLIMIT_MEMLOCK, &zero);
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(3);
    std::string text;
    try {
      const RealtimeScope scope({true, 50, CPU_SETSIZE - 1});
      text = scope.grant().scheduler + "\n";
      for (const auto& r : scope.grant().refusals) text += r + "\n";
    } catch (const std::exception& e) {
      text = std::string("threw: ") + e.what();
    }
    (void)!write(fds[1], text.data(), text.size());
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK_THAT(text, Catch::StartsWith("SCHED_OTHER\n"));
  CHECK_THAT(text, Catch::Contains("SCHED_FIFO priority 50 refused") && Catch::Contains("running at normal priority"));
  // AddressSanitizer intercepts mlockall and makes it succeed without locking anything
  if (!testing::kSanitized) CHECK_THAT(text, Catch::Contains("memory not locked (mlockall"));
  CHECK_THAT(text, Catch::Contains("not pinned to CPU 1023") && Catch::Contains("running on any CPU"));
  CHECK_THROWS_WITH(RealtimeScope({false, 100, -1}), Catch::Contains("--rt-priority 100: SCHED_FIFO priorities are 1 ... 99"));
  CHECK_THROWS_WITH(RealtimeScope({false, 0, -2}), Catch::Contains("--cpu -2"));
}

TEST_CASE("seatbench realtime writes its deadlines and says what is wrong with its input") {
  using testing::RunCli;
  const auto dir = testing::Scratch("realtime");
  const auto out = (dir / "rt").string();
  const auto ok = RunCli("realtime --controller smc --duration 1.2 --no-mlock --out " + out);
  INFO(ok.output);
  REQUIRE(ok.exit_code == 0);
  CHECK_THAT(ok.output, Catch::Contains("realtime: smc on paper_road (mr)") && Catch::Contains("wake-up latency") &&
                            Catch::Contains("deadlines: "));
  std::ifstream in(out + "/realtime.json");
  const auto doc = plant::Json::parse(in);
  CHECK(doc["realtime"]["deadlines"]["cycles"] == 1200);
  CHECK(doc["realtime"]["plant"] == "in_process");
  CHECK(doc["run"]["metrics"].contains("seat_a_w_m_per_s2"));
  CHECK(std::filesystem::exists(out + "/report.html"));
  CHECK(std::filesystem::exists(out + "/histogram.csv"));

  const auto bad_period = RunCli("realtime --period 1parsec --out " + out + "_x");
  CHECK(bad_period.exit_code == 2);
  CHECK_THAT(bad_period.output, Catch::Contains("--period '1parsec'"));
  const auto bad_law = RunCli("realtime --controller nope --duration 2 --out " + out + "_x");
  CHECK(bad_law.exit_code == 2);
  CHECK_THAT(bad_law.output, Catch::Contains("nope"));
  const auto no_plant = RunCli("realtime --plant 127.0.0.1:9 --link-timeout 0.3 --duration 2 --out " + out + "_x");
  CHECK(no_plant.exit_code == 2);
  CHECK_THAT(no_plant.output, Catch::Contains("no answer from the plant at udp://127.0.0.1:9"));
  CHECK_FALSE(std::filesystem::exists(out + "_x"));
}

TEST_CASE("a malformed datagram from the plant stops seatbench realtime with exit 2 naming the field") {
  link::UdpSocket fake;
  fake.Bind({"127.0.0.1", 0});
  const int port = fake.LocalPort();
  // answer the hello with a measurement of another protocol version
  auto peer = std::async(std::launch::async, [&fake] {
    link::RxBuffer rx{};
    const auto r = fake.Receive(rx, MonotonicNs() + 5'000'000'000);
    if (!r) return false;
    fake.SetPeer(r->from);
    link::Buffer b{};
    const std::size_t n = link::Encode(link::Measurement{}, b);
    b[4] = 7;  // version 7
    return fake.Send({b.data(), n});
  });
  const auto dir = testing::Scratch("realtime_bad_datagram");
  const auto res = testing::RunCli("realtime --duration 2 --plant 127.0.0.1:" + std::to_string(port) + " --out " +
                                   (dir / "rt").string());
  CHECK(peer.get());
  INFO(res.output);
  CHECK(res.exit_code == 2);
  CHECK_THAT(res.output, Catch::Contains("field 'version' is 7, this seatbench speaks protocol 1"));
  CHECK_FALSE(std::filesystem::exists(dir / "rt"));
}

}  // namespace
}  // namespace seatbench::bench
