// Distributed mode on loopback: the simulator, the master and three agents as five processes
// of the real binary over Cyclone DDS (config/dds/cyclonedds-loopback.xml), each test on its own
// domain. Faults are real: kill -9 of a process in mid-mission.
#include <fcntl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>

#include "comms/foreign_dds.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMissionWall = 240;  // [s] the longest a test waits for a mission (it takes ~10 s)

class Processes {
 public:
  explicit Processes(std::string dir) : dir_(std::move(dir)) {}
  ~Processes() {
    for (auto& [name, pid] : pids_) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
  void Start(const std::string& name, std::vector<std::string> args) { Spawn(INTERCEPTOR_BIN, name, std::move(args)); }
  void Spawn(const char* program, const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), program);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string log = dir_ + "/" + name + ".log";
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, program, &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    pids_[name] = pid;
  }
  // The binary in network namespace `netns` (ip netns exec, which execs it: the same process id)
  // with its own CYCLONEDDS_URI.
  void StartIn(const std::string& netns, const std::string& dds_uri, const std::string& name,
               std::vector<std::string> args) {
    args.insert(args.begin(), {"netns", "exec", netns, "env", "CYCLONEDDS_URI=" + dds_uri, INTERCEPTOR_BIN});
    Spawn(kIp, name, std::move(args));
  }
  static constexpr const char* kIp = "/usr/sbin/ip";
  // A signal to a running process, by its id.
  void Signal(const std::string& name, int signal) { kill(pids_.at(name), signal); }
  void Kill9(const std::string& name) {
    const pid_t pid = pids_.at(name);
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    pids_.erase(name);
  }
  // The exit status, or -1 when it has not exited within the time.
  int Wait(const std::string& name, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    const pid_t pid = pids_.at(name);
    while (Clock::now() < end) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pids_.erase(name);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return -1;
  }
  std::string Log(const std::string& name) const {
    std::ifstream in(dir_ + "/" + name + ".log");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

 private:
  std::string dir_;
  std::map<std::string, pid_t> pids_;
};

class DistributedTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::string(TEST_OUT_DIR) + "/" + info->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::string src =
        std::getenv("INTERCEPTOR_SOURCE_DIR") ? std::getenv("INTERCEPTOR_SOURCE_DIR") : INTERCEPTOR_SOURCE_DIR;
    setenv("CYCLONEDDS_URI", ("file://" + src + "/config/dds/cyclonedds-loopback.xml").c_str(), 1);
    domain_ = std::to_string(10 + IndexInSuite(info));
    procs_ = std::make_unique<Processes>(dir_);
  }
  // Each test its own domain (and ports): its place in the suite, the same in every process
  // ctest starts for one test; a hash of the name gave two tests run side by side one domain.
  static int IndexInSuite(const ::testing::TestInfo* info) {
    const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    for (int i = 0; i < suite->total_test_count(); ++i)
      if (suite->GetTestInfo(i) == info) return i;
    return 79;
  }
  std::vector<std::string> Common() const {
    std::vector<std::string> a = {"--seed", "4", "--domain", domain_};
    if (!scenario_.empty()) a.insert(a.end(), {"--scenario", scenario_});
    if (!pki_.empty()) a.insert(a.end(), {"--secure", pki_});
    if (!isolated_.empty()) a.insert(a.end(), {"--link-domain", LinkDomain()});
    return a;
  }
  std::string LinkDomain() const { return std::to_string(100 + std::stoi(domain_)); }
  // A Cyclone domain on these addresses, discovering these peers (unicast, as the loopback
  // configuration), with `extra` inside it.
  static std::string DomainXml(const std::string& id, const std::vector<std::string>& addresses,
                               const std::vector<std::string>& peers, const std::string& extra = "") {
    std::string x = "  <Domain Id=\"" + id + "\">\n    <General><Interfaces>";
    for (const std::string& a : addresses) x += "<NetworkInterface address=\"" + a + "\"/>";
    x += "</Interfaces><AllowMulticast>false</AllowMulticast></General>\n    <Discovery><ParticipantIndex>auto"
         "</ParticipantIndex><MaxAutoParticipantIndex>60</MaxAutoParticipantIndex><Peers>";
    for (const std::string& p : peers) x += "<Peer address=\"" + p + "\"/>";
    // A participant unheard for 2 s is gone; the others are looked for every second, so that a
    // partition's two sides find each other again within about one.
    x += "</Peers><LeaseDuration>2s</LeaseDuration><SPDPInterval>1s</SPDPInterval></Discovery>\n"
         "    <Internal><NackDelay>0ms</NackDelay>" +
         extra + "</Internal>\n    <Tracing><Verbosity>severe</Verbosity></Tracing>\n  </Domain>\n";
    return x;
  }
  // `uav`'s agent alone in a network namespace the test makes: its fleet network (the bus's
  // domain) on one veth pair, its vehicle's lockstep link (--link-domain) on another, so that
  // Partition() cuts it from the fleet and not from its vehicle. False where this machine makes
  // no namespaces (not root, no ip).
  bool Isolate(const std::string& uav) {
    netns_ = "itest" + domain_;
    const std::string n = domain_;
    const std::string radio = "10." + n + ".1.", link = "10." + n + ".2.";
    radio_veth_ = "vr" + n + "h";
    const std::string cmd = "{ ip netns add " + netns_ + " && ip link add vr" + n + "h type veth peer name vr" + n +
                            "n && ip link add vv" + n + "h type veth peer name vv" + n + "n && ip link set vr" + n +
                            "n netns " + netns_ + " && ip link set vv" + n + "n netns " + netns_ + " && ip addr add " +
                            radio + "1/24 dev vr" + n + "h && ip addr add " + link + "1/24 dev vv" + n +
                            "h && ip link set vr" + n + "h up && ip link set vv" + n + "h up && ip netns exec " +
                            netns_ + " sh -c 'ip addr add " + radio + "2/24 dev vr" + n + "n && ip addr add " + link +
                            "2/24 dev vv" + n + "n && ip link set vr" + n + "n up && ip link set vv" + n +
                            "n up && ip link set lo up'; } > " + dir_ + "/netns.log 2>&1";
    if (geteuid() != 0 || std::system(cmd.c_str()) != 0) {
      RemoveNamespace();
      return false;
    }
    const auto xml = [&](const std::string& extra, bool inside) {
      const std::string self = inside ? "2" : "1", other = inside ? "1" : "2";
      std::vector<std::string> fleet = {radio + self}, vehicle = {link + self};
      std::vector<std::string> fleet_peers = {radio + other}, vehicle_peers = {link + other};
      if (!inside) {
        fleet.insert(fleet.begin(), "127.0.0.1"), vehicle.insert(vehicle.begin(), "127.0.0.1");
        fleet_peers.insert(fleet_peers.begin(), "127.0.0.1"), vehicle_peers.insert(vehicle_peers.begin(), "127.0.0.1");
      }
      return "<CycloneDDS xmlns=\"https://cdds.io/config\">\n" + DomainXml(domain_, fleet, fleet_peers, extra) +
             DomainXml(LinkDomain(), vehicle, vehicle_peers, extra) + "</CycloneDDS>\n";
    };
    std::ofstream(dir_ + "/root.xml") << xml("", false);
    std::ofstream(dir_ + "/netns.xml") << xml("", true);
    for (const auto& [u, per_mille] : loss_)
      std::ofstream(lossy_[u] = dir_ + "/" + u + "-lossy.xml") << xml(LossXml(per_mille), false);
    setenv("CYCLONEDDS_URI", ("file://" + dir_ + "/root.xml").c_str(), 1);
    isolated_ = uav;
    return true;
  }
  void Partition(bool cut) {
    const std::string cmd = "ip link set " + radio_veth_ + (cut ? " down" : " up");
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  void RemoveNamespace() {
    if (netns_.empty()) return;
    const std::string n = domain_;
    const std::string cmd = "ip link del vr" + n + "h 2>/dev/null; ip link del vv" + n +
                            "h 2>/dev/null; ip netns del " + netns_ + " 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) std::printf("could not remove %s\n", netns_.c_str());
  }
  void TearDown() override {
    procs_.reset();  // every process stopped (by its id) before its namespace goes
    RemoveNamespace();
  }
  // Cyclone's loss knob, and heartbeats every 2 ms: a lost sample is asked for again within one
  // (the receivers NACK at once), and the lockstep waits that long, not Cyclone's default 100 ms.
  static std::string LossXml(int per_mille) {
    return "<HeartbeatInterval min=\"1ms\" minsched=\"1ms\">2ms</HeartbeatInterval><Test><XmitLossiness>" +
           std::to_string(per_mille) + "</XmitLossiness></Test>";
  }
  // The fleet's DDS Security material (scripts/fleet-pki.sh), every process started --secure.
  void Secure(const std::string& extra = "") {
    pki_ = dir_ + "/pki";
    const std::string cmd = std::string(INTERCEPTOR_SOURCE_DIR) + "/scripts/fleet-pki.sh " + pki_ + " " + extra +
                            " > " + dir_ + "/pki.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  // Each test its own UDP ports, as its own domain.
  int MavlinkPort() const { return 20000 + 100 * std::stoi(domain_); }
  // Every vehicle behind an emulated autopilot over MAVLink 2 on UDP (sim --serve --vehicles),
  // each link signed with its own key when `signed_links`.
  void OverMavlink(const std::string& vehicles, bool signed_links = false) {
    vehicles_ = vehicles;
    if (!signed_links) return;
    keys_ = dir_ + "/keys";
    std::filesystem::create_directories(keys_);
    for (int u = 1; u <= 3; ++u) {
      std::ofstream key(keys_ + "/uav" + std::to_string(u) + ".key");
      for (int i = 0; i < 32; ++i) key << "0123456789abcdef"[(u * 7 + i * 5) % 16] << "0123456789abcdef"[(i * 3) % 16];
    }
  }
  // `uav`'s agent drops this share of the packets it sends (Cyclone's Internal/Test/XmitLossiness,
  // per mille, in a copy of the loopback configuration that only its process loads).
  void Lossy(const std::string& uav, int per_mille) {
    std::ifstream in(std::string(INTERCEPTOR_SOURCE_DIR) + "/config/dds/cyclonedds-loopback.xml");
    std::string xml(std::istreambuf_iterator<char>(in), {});
    const std::string end = "  </Domain>";
    ASSERT_NE(xml.find(end), std::string::npos);
    xml.insert(xml.find(end), "    <Internal>" + LossXml(per_mille) + "</Internal>\n");
    loss_[uav] = per_mille;
    lossy_[uav] = dir_ + "/" + uav + "-lossy.xml";
    std::ofstream(lossy_[uav]) << xml;
  }
  // The default scenario with `faults` in its place.
  void WithFaults(const std::string& faults) {
    std::ifstream in(std::string(INTERCEPTOR_SOURCE_DIR) + "/config/challenge1.yaml");
    std::string yaml(std::istreambuf_iterator<char>(in), {});
    const std::string none = "faults: []";
    ASSERT_NE(yaml.find(none), std::string::npos);
    yaml.replace(yaml.find(none), none.size(), "faults: " + faults);
    scenario_ = dir_ + "/scenario.yaml";
    std::ofstream(scenario_) << yaml;
  }
  void StartMaster(const std::string& name = "master") {
    auto a = Common();
    a.insert(a.begin(), "master");
    procs_->Start(name, a);
  }
  // speed: the simulator's pace in simulated seconds per wall second (0: as fast as it goes).
  void StartAll(double speed = 0) {
    if (sim_manipulators_) StartSimFirst(speed);
    StartMaster();
    int index = 0;
    for (const std::string u : {"uav1", "uav2", "uav3"}) {
      auto a = Common();
      a.insert(a.begin(), {"agent", "--uav", u});
      if (vehicles_ == "px4-dds")  // PX4 instance `index`: namespace px4_<index>, none for the first
        a.insert(a.end(), {"--vehicle", index == 0 ? "px4:dds" : "px4:dds:px4_" + std::to_string(index)});
      else if (vehicles_ != "native")
        a.insert(a.end(), {"--vehicle", "mavlink:udpin://127.0.0.1:" + std::to_string(MavlinkPort() + index)});
      if (!keys_.empty()) a.insert(a.end(), {"--vehicle-key", keys_ + "/" + u + ".key"});
      if (const auto lossy = lossy_.find(u); lossy != lossy_.end()) a.insert(a.end(), {"--dds-config", lossy->second});
      if (const auto m = manipulators_.find(u); m != manipulators_.end())
        a.insert(a.end(), {"--manipulator", m->second});
      if (sim_manipulators_) a.insert(a.end(), {"--manipulator", DeviceArg(u, "--manipulator")});
      if (u == isolated_)
        procs_->StartIn(netns_, "file://" + dir_ + "/netns.xml", u, a);
      else
        procs_->Start(u, a);
      ++index;
    }
    if (!sim_manipulators_) StartSim(speed);
  }
  void StartSim(double speed) {
    auto a = Common();
    a.insert(a.begin(), {"sim", "--serve", "--json", "--out", dir_ + "/" + run_, "--speed", std::to_string(speed),
                         "--vehicles", vehicles_, "--mavlink-port", std::to_string(MavlinkPort())});
    if (!keys_.empty()) a.insert(a.end(), {"--vehicle-keys", keys_});
    if (sim_manipulators_) a.insert(a.end(), {"--manipulators", "pty"});
    procs_->Start("sim", a);
  }
  // The simulator before the agents: its controllers' pseudo-terminals are named in
  // run/devices/<uav>.args once it is up.
  void StartSimFirst(double speed) {
    StartSim(speed);
    const std::string last = dir_ + "/" + run_ + "/devices/uav3.args";
    for (int i = 0; i < 300 && !std::filesystem::exists(last); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(std::filesystem::exists(last)) << procs_->Log("sim");
  }
  // The line after `option` in the simulator's run/devices/<uav>.args.
  std::string DeviceArg(const std::string& uav, const std::string& option) const {
    std::ifstream in(dir_ + "/" + run_ + "/devices/" + uav + ".args");
    for (std::string line; std::getline(in, line);)
      if (line == option && std::getline(in, line)) return line;
    ADD_FAILURE() << "no " << option << " for " << uav;
    return "";
  }
  // The simulated time the run has reached, from its events (flushed every simulated second).
  double SimTime() const {
    std::ifstream in(dir_ + "/" + run_ + "/events.jsonl");
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty() && line.back() == '}') last = line;
    if (last.empty()) return 0;
    return nlohmann::json::parse(last)["t"].get<double>();
  }
  // The simulated time of the last whole line of telemetry.csv (a line a vehicle a step, flushed
  // every 50 steps): finer than the events, which may be seconds apart.
  double TelemetryTime() const {
    std::ifstream in(dir_ + "/" + run_ + "/telemetry.csv", std::ios::ate);
    if (!in) return 0;
    const std::streamoff size = in.tellg();
    const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
    in.seekg(from);
    std::string tail(static_cast<std::size_t>(size - from), '\0');
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    const auto end = tail.rfind('\n');
    if (end == std::string::npos || end == 0) return 0;
    const auto start = tail.rfind('\n', end - 1);
    const std::string line = tail.substr(start == std::string::npos ? 0 : start + 1, end);
    return std::isdigit(static_cast<unsigned char>(line[0])) ? std::atof(line.c_str()) : 0;
  }
  void WaitForTelemetryTime(double t) {
    WaitUntil([&] { return TelemetryTime() >= t; });
    ASSERT_GE(TelemetryTime(), t) << procs_->Log("sim");
  }
  // Polls `done` until it holds or the mission's wall time is up.
  static void WaitUntil(const std::function<bool()>& done) {
    const auto end = Clock::now() + std::chrono::duration<double>(kMissionWall);
    while (!done() && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  void WaitForSimTime(double t) {
    WaitUntil([&] { return SimTime() >= t; });
    ASSERT_GE(SimTime(), t) << procs_->Log("sim");
  }
  // Until n of the agents (not the simulator's own record of a node) have said `kind`.
  void WaitForAgentEvents(const std::string& kind, std::size_t n) {
    const auto count = [&] {
      std::size_t c = 0;
      for (const auto& e : Events(kind)) c += e["uav"] != "master";
      return c;
    };
    WaitUntil([&] { return count() >= n; });
    ASSERT_GE(count(), n) << procs_->Log("sim");
  }
  nlohmann::json FinishAndSummary() {
    EXPECT_EQ(procs_->Wait("sim", kMissionWall), 0) << procs_->Log("sim");
    std::ifstream in(dir_ + "/" + run_ + "/summary.json");
    EXPECT_TRUE(in.good()) << procs_->Log("sim");
    return in ? nlohmann::json::parse(in) : nlohmann::json();
  }
  // What a distributed run owes: the whole mission flown across the processes. The ball is the one
  // part left to chance: a grab misses (the basket's rim or side knocks the ball off its tether) in
  // about 1 of 10 missions of the in-process campaigns, and which attempts a distributed run makes
  // depends on when the master's messages land, which the load of the machine decides. So a grab
  // that reached the ball and knocked it off stands for the capture here; the capture rate itself is
  // measured by the in-process missions, which are repeatable (tests/integration/mission_test.cc and
  // `interceptor campaign`).
  void ExpectTheMissionFlownUpToTheGrabsAim(const nlohmann::json& s) const {
    EXPECT_EQ(s["balloons"]["popped"], s["balloons"]["total"]) << s.dump(1);
    EXPECT_EQ(s["landed_in_zone"].get<int>(), 3) << s.dump(1);
    for (const char* k : {"uav_collisions", "crashes", "net_contacts"}) EXPECT_EQ(s["safety"][k].get<int>(), 0) << k;
    ExpectAGrabDecidedTheBall(s);
    if (s["ball"]["captured"].get<bool>()) {
      EXPECT_TRUE(s["mission_complete"].get<bool>()) << s.dump(1);
    }
  }
  // The ball caught, or knocked off its tether by a grabber's basket in its grab task.
  void ExpectAGrabDecidedTheBall(const nlohmann::json& s) const {
    if (s["ball"]["captured"].get<bool>()) return;
    std::set<std::string> grabbers;
    for (const auto& sw : Events("task_switch"))
      if (sw["to"] == "grab") grabbers.insert(sw["uav"].get<std::string>());
    std::string knocked_by;
    for (const auto& e : Events("ball_released"))
      if (grabbers.count(e["uav"].get<std::string>())) knocked_by = e["uav"];
    EXPECT_FALSE(knocked_by.empty()) << "neither caught nor knocked off by a grab: " << s.dump(1);
    std::printf("the ball was not caught: %s's grab knocked it off its tether (contacts: %s)\n", knocked_by.c_str(),
                s["ball"]["contacts"].dump().c_str());
  }
  std::vector<nlohmann::json> Events(const std::string& kind) const {
    std::vector<nlohmann::json> out;
    std::ifstream in(dir_ + "/" + run_ + "/events.jsonl");
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line.back() != '}') continue;  // a line the simulator is still writing
      if (auto j = nlohmann::json::parse(line); j["kind"] == kind) out.push_back(j);
    }
    return out;
  }
  void LandsEveryVehicleOnTheOrder(const std::function<void()>& order, const std::string& reason);
  void FliesTheMissionThroughAutopilots(const std::string& kind, bool signed_links = false);
  std::string dir_, domain_;
  std::string vehicles_ = "native", keys_, scenario_, pki_;
  std::map<std::string, std::string> lossy_;         // uav -> its agent's --dds-config
  std::string run_ = "run";                          // the simulator's run folder in dir_
  std::map<std::string, std::string> manipulators_;  // uav -> its agent's --manipulator
  bool sim_manipulators_ = false;                    // every arm behind the simulator's controllers
  std::map<std::string, int> loss_;                  // uav -> its agent's loss [per mille]
  std::string isolated_, netns_, radio_veth_;        // Isolate(): the vehicle, its namespace, its fleet link
  std::unique_ptr<Processes> procs_;
};

// A participant of someone else's without an identity (Cyclone's C API and the IDL's types, none
// of our node code), for the first 8 s of the mission or until stopped, and a reader of the
// heartbeats it counts. Malformed: set-points under uav1's name with a NaN velocity (before the
// checks, one froze the simulator's clock at 0) and assignments to uav2 (`task`, `seq`: out of
// range, or a landing with the largest sequence number, which once locked the real master out).
// Well-formed, the attacks a valid sample allows: uav1 ordered up at 5 m/s (the hijack), uav2
// ordered to land with the largest sequence number (the lock-out), uav1's "grabbed" (forged
// progress), and a set-point writer under uav2's name opened and closed (the remote kill).
class Outsider {
 public:
  enum class Samples { kMalformed, kWellFormed };
  Outsider(int domain, std::uint8_t task, int seq, Samples kind = Samples::kMalformed)
      : pp_(dds_create_participant(domain, nullptr, nullptr)) {
    using interceptor::testing::ForeignWriter;
    setpoints_ = ForeignWriter(pp_, &interceptor_msgs_msg_dds__Setpoint__desc, "rt/interceptor/sim/setpoint");
    assignments_ = ForeignWriter(pp_, &interceptor_msgs_msg_dds__TaskAssignment__desc, "rt/interceptor/task_assignment",
                                 /*latched=*/true);
    statuses_ = ForeignWriter(pp_, &interceptor_msgs_msg_dds__TaskStatus__desc, "rt/interceptor/task_status", true);
    const dds_entity_t t =
        dds_create_topic(pp_, &interceptor_msgs_msg_dds__Heartbeat__desc, "rt/interceptor/heartbeat", nullptr, nullptr);
    heartbeats_reader_ = dds_create_reader(pp_, t, nullptr, nullptr);
    thread_ = std::thread([this, task, seq, kind] { Run(task, seq, kind == Samples::kWellFormed); });
  }
  ~Outsider() {
    Stop();
    dds_delete(pp_);
  }
  Outsider(const Outsider&) = delete;
  Outsider& operator=(const Outsider&) = delete;
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  long heartbeats_heard() const { return heartbeats_; }

 private:
  void Run(std::uint8_t task, int seq, bool well_formed) {
    const auto end = Clock::now() + std::chrono::seconds(8);
    dds_entity_t kill_writer = 0;
    for (std::uint64_t i = 1; !stop_ && Clock::now() < end; ++i) {
      interceptor_msgs_msg_dds__Setpoint_ sp{};
      sp.uav = const_cast<char*>("uav1");
      sp.step = i;
      sp.stamp = well_formed ? 1.0 : std::nan("");
      sp.v_w = {well_formed ? 0.0 : std::nan(""), 0, well_formed ? 5.0 : 30.0};
      dds_write(setpoints_, &sp);
      interceptor_msgs_msg_dds__TaskAssignment_ a{};
      a.uav = const_cast<char*>("uav2");
      a.seq = seq;
      a.task = task;
      a.reason = const_cast<char*>("foreign");
      a.stamp = 1.0;
      dds_write(assignments_, &a);
      if (well_formed) {
        Forge(i);
        if (i == 10) kill_writer = SetpointWriterNamed("uav2");
        if (i == 20) dds_delete(kill_writer);
      }
      void* samples[4] = {};
      dds_sample_info_t infos[4];
      if (const dds_return_t n = dds_take(heartbeats_reader_, samples, infos, 4, 4); n > 0) {
        heartbeats_ += n;
        dds_return_loan(heartbeats_reader_, samples, n);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // uav1's forged "grabbed".
  void Forge(std::uint64_t i) {
    interceptor_msgs_msg_dds__TaskStatus_ st{};
    st.uav = const_cast<char*>("uav1");
    st.task = 4;  // grab
    st.assignment_seq = 3;
    st.event = const_cast<char*>("grabbed");
    st.detail = const_cast<char*>("");
    st.stamp = 1.0 + 0.02 * static_cast<double>(i);
    st.point_w = {std::nan(""), std::nan(""), std::nan("")};
    st.grabbed = true;
    dds_write(statuses_, &st);
  }
  // A set-point writer as an agent's, named `uav` (user data, 0.5 s liveliness), with one sample.
  dds_entity_t SetpointWriterNamed(const char* uav) {
    const dds_entity_t t = dds_create_topic(pp_, &interceptor_msgs_msg_dds__Setpoint__desc,
                                            "rt/interceptor/sim/setpoint", nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(500));
    dds_qset_userdata(q, uav, std::strlen(uav));
    const dds_entity_t w = dds_create_writer(pp_, t, q, nullptr);
    dds_delete_qos(q);
    interceptor_msgs_msg_dds__Setpoint_ sp{};
    sp.uav = const_cast<char*>(uav);
    sp.step = 1;
    sp.stamp = 1.0;
    dds_write(w, &sp);
    return w;
  }
  dds_entity_t pp_, setpoints_ = 0, assignments_ = 0, statuses_ = 0, heartbeats_reader_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<long> heartbeats_{0};
  std::thread thread_;
};

// Without security, the outsider's samples are refused by the checks and counted for the
// sender they name; the mission flies as without them.
TEST_F(DistributedTest, ForeignSamplesWithNaNsAndBadEnumsAreRefusedAndTheMissionFlies) {
  Outsider outsider(std::stoi(domain_), /*task=*/250, /*seq=*/1000);
  StartAll();
  const nlohmann::json s = FinishAndSummary();
  outsider.Stop();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);
  const nlohmann::json& refused = s["refused_samples"];
  EXPECT_GT(refused["setpoints"]["uav1"]["non_finite"].get<long>(), 10) << refused.dump(1);
  EXPECT_GT(refused["bus"]["master"]["bad_enum"].get<long>(), 10) << refused.dump(1);
  EXPECT_EQ(procs_->Wait("uav2", 10), 0) << procs_->Log("uav2");
  EXPECT_NE(procs_->Log("uav2").find("\"refused_samples\""), std::string::npos) << procs_->Log("uav2");
}

// Without security, the attacks a well-formed sample allows, replayed once the fleet flies: the
// hijack, the lock-out, the forged progress and the remote kill each fail, refused as not their
// names' owners (PeerLiveliness) and counted; the mission flies as without them.
TEST_F(DistributedTest, WithoutSecurityTheWellFormedAttacksAreRefusedAsNotTheOwnersAndTheMissionFlies) {
  StartAll();
  WaitForSimTime(3);  // the fleet's names are owned
  Outsider outsider(std::stoi(domain_), static_cast<std::uint8_t>(8) /* land */, 2147483647,
                    Outsider::Samples::kWellFormed);
  const nlohmann::json s = FinishAndSummary();
  outsider.Stop();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);  // no remote kill
  const nlohmann::json& refused = s["refused_samples"];
  EXPECT_GT(refused["setpoints"]["uav1"]["not_owner"].get<long>(), 10) << refused.dump(1);  // no hijack
  EXPECT_GE(refused["setpoints"]["uav2"]["not_owner"].get<long>(), 1) << refused.dump(1);
  EXPECT_GT(refused["bus"]["uav1"]["not_owner"].get<long>(), 10) << refused.dump(1);  // no forged grab
  EXPECT_GT(refused["bus"]["master"]["not_owner"].get<long>(), 10) << refused.dump(1);
  EXPECT_EQ(procs_->Wait("uav2", 10), 0) << procs_->Log("uav2");
  const std::string uav2 = procs_->Log("uav2");
  EXPECT_NE(uav2.find("\"not_owner\""), std::string::npos) << uav2;  // no lock-out: it took its master's
  EXPECT_EQ(procs_->Wait("master", 10), 0) << procs_->Log("master");
  EXPECT_NE(procs_->Log("master").find("\"not_owner\""), std::string::npos) << procs_->Log("master");
}

// A real network's loss: uav3's agent (the popper) loses 30 % of the packets it sends. The
// mission completes as without it: reliable topics resend, the vehicle is never taken for lost.
// 30 % loss on uav3's every packet and, where this machine makes network namespaces, uav2 (the
// grabber after the ball from 14 s on, after seed 4's handover) cut from the fleet's network for
// 20 s of the mission (its namespace's fleet link down; its vehicle's own link up): the master
// takes it for lost and gives the ball to uav1, uav2 alone leaves the ball's airspace for its
// standby (Agent::Alone), rejoins when the link is back, and the mission flies without a
// collision.
TEST_F(DistributedTest, WithThirtyPercentLossOnOneVehicleAndAPartitionOfAnotherTheMissionCompletes) {
  Lossy("uav3", 300);
  const bool partitioned = Isolate("uav2");
  if (!partitioned) std::printf("no network namespaces here (root and ip needed): the loss alone\n");
  StartAll(/*speed=*/partitioned ? 5 : 0);
  if (partitioned) {
    constexpr double kCut = 20, kPartition = 20;  // [s] simulated
    WaitForTelemetryTime(kCut);
    Partition(true);
    const double cut_at = TelemetryTime();
    WaitForTelemetryTime(cut_at + kPartition);
    Partition(false);
    std::printf("uav2 cut from the fleet from %.1f to %.1f s\n", cut_at, TelemetryTime());
  }
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);
  std::printf("30 %% loss on uav3: %s\n", s["distributed"]["traffic"]["uav3"].dump().c_str());
  if (!partitioned) return;
  const std::string master = procs_->Log("master");
  EXPECT_NE(master.find("heartbeat lost: failed while on"), std::string::npos) << master;
  EXPECT_NE(master.find("\"reason\":\"rejoined\",\"t\""), std::string::npos) << master;
  EXPECT_EQ(procs_->Wait("uav2", 10), 0) << procs_->Log("uav2");
  const std::string uav2 = procs_->Log("uav2");
  const auto alone = uav2.find("alone: cut off from the fleet");
  std::printf("uav2 %s\n", alone == std::string::npos ? "was on no ball task when cut off"
                                                      : uav2.substr(uav2.rfind('{', alone), 160).c_str());
}

// One sender floods one topic: 10,000 well-formed states a second under uav1's name (not its
// owner). The samples are taken and refused, the readers' queues are bounded, and the mission
// flies; each agent's tick times (its agent_ticks line) are printed beside a mission without the
// flood, flown in the same test (a figure for the report, not a pass mark).
TEST_F(DistributedTest, AFloodOfTenThousandSamplesASecondDoesNotStarveTheControlLoop) {
  const auto ticks = [&](const std::string& uav) {
    std::istringstream lines(procs_->Log(uav));
    for (std::string line; std::getline(lines, line);)
      if (line.find("\"agent_ticks\"") != std::string::npos) return nlohmann::json::parse(line)["tick_ms"];
    return nlohmann::json();
  };
  StartAll();
  nlohmann::json quiet = FinishAndSummary();
  ASSERT_FALSE(quiet.is_null());
  for (const char* p : {"master", "uav1", "uav2", "uav3"}) ASSERT_EQ(procs_->Wait(p, 10), 0) << procs_->Log(p);
  const nlohmann::json quiet_ticks = ticks("uav2");
  run_ = "flooded";
  StartAll();
  WaitForSimTime(3);
  long sent = 0;
  {
    const dds_entity_t pp = dds_create_participant(std::stoi(domain_), nullptr, nullptr);
    const dds_entity_t w =
        interceptor::testing::ForeignWriter(pp, &interceptor_msgs_msg_dds__UavState__desc, "rt/interceptor/uav_state");
    interceptor_msgs_msg_dds__UavState_ st{};
    st.uav = const_cast<char*>("uav1");
    st.p_w = {0, 0, 5};
    const auto start = Clock::now();
    const std::string summary = dir_ + "/" + run_ + "/summary.json";
    for (int slot = 0; !std::filesystem::exists(summary) && slot < 3000; ++slot) {  // 10 ms slots, at most 30 s
      for (int i = 0; i < 100; ++i, ++sent) {
        st.stamp = 3.0 + static_cast<double>(sent) * 1e-4;
        dds_write(w, &st);
      }
      std::this_thread::sleep_until(start + std::chrono::milliseconds(10 * (slot + 1)));
    }
    const double rate = static_cast<double>(sent) / std::chrono::duration<double>(Clock::now() - start).count();
    std::printf("flood: %ld states at %.0f a second\n", sent, rate);
    dds_delete(pp);
  }
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);
  EXPECT_GT(s["refused_samples"]["bus"]["uav1"]["not_owner"].get<long>(), 1000) << s["refused_samples"].dump();
  for (const char* p : {"master", "uav1", "uav2", "uav3"}) EXPECT_EQ(procs_->Wait(p, 10), 0) << procs_->Log(p);
  std::printf("uav2's tick [ms] without the flood %s, under it %s; mission wall time %.2f s against %.2f s\n",
              quiet_ticks.dump().c_str(), ticks("uav2").dump().c_str(), s.value("wall_time_s", 0.0),
              quiet.value("wall_time_s", 0.0));
}

// The popper's arm and needles behind a controller on a serial line: uav3's agent talks to a
// controller emulator over a pseudo-terminal (the test's, written from the protocol's table) for
// the whole mission: the handshake, heartbeats throughout, the needles armed while it pops.
// Every vehicle's arm and basket behind the simulator's emulated controller on a
// pseudo-terminal (sim --serve --manipulators pty), each agent on its serial line: the arms move
// on the agents' commands over the line, the grab is confirmed by the basket's switches as the
// line reports them, and the mission flies.
TEST_F(DistributedTest, EveryArmAndBasketOverTheSerialProtocolToTheSimulatorsControllers) {
  sim_manipulators_ = true;
  StartAll(/*speed=*/20);
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  for (const std::string u : {"uav1", "uav2", "uav3"}) {
    EXPECT_EQ(procs_->Wait(u, 10), 0) << procs_->Log(u);
    const nlohmann::json& c = s["manipulators"][u];
    EXPECT_TRUE(c["connected"].get<bool>()) << c;
    EXPECT_GT(c["lines_in"].get<long>(), 20) << c;
    EXPECT_EQ(c["rejected"].get<long>() + c["unexpected"].get<long>() + c["silences"].get<long>(), 0) << c;
    const std::string log = procs_->Log(u);
    EXPECT_NE(log.find("\"firmware\":\"interceptor-sim-" + u + "\""), std::string::npos) << log;
    EXPECT_NE(log.find("\"status\":\"ready\""), std::string::npos) << log;
  }
}

// A second agent of a live vehicle refuses to fly it and says so; the vehicle flies on.
TEST_F(DistributedTest, ASecondAgentOfALiveVehicleRefusesToFlyItAndTheMissionFlies) {
  StartAll();
  WaitForSimTime(10);
  auto a = Common();
  a.insert(a.begin(), {"agent", "--uav", "uav1"});
  procs_->Start("uav1_again", a);
  EXPECT_EQ(procs_->Wait("uav1_again", 30), 2) << procs_->Log("uav1_again");
  EXPECT_NE(procs_->Log("uav1_again").find("uav1 already has a live agent"), std::string::npos)
      << procs_->Log("uav1_again");
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);
}

// A second master stands by while the first lives (the older commands), then takes command
// when the first is killed; the mission completes under it.
TEST_F(DistributedTest, ASecondMasterStandsByAndTakesCommandWhenTheFirstIsKilled) {
  StartAll(/*speed=*/10);
  WaitForSimTime(10);
  StartMaster("master2");
  WaitForSimTime(25);
  EXPECT_NE(procs_->Log("master2").find("standing by: an older master commands"), std::string::npos)
      << procs_->Log("master2");
  // Standing by, it assigned nothing: each line it logged rebuilds its view or says why it waits.
  std::istringstream lines(procs_->Log("master2"));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const std::string reason = nlohmann::json::parse(line).value("reason", "");
    EXPECT_TRUE(reason.rfind("view rebuilt", 0) == 0 || reason.rfind("second master heard", 0) == 0 ||
                reason.rfind("standing by", 0) == 0)
        << line;
  }
  procs_->Kill9("master");
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_NE(procs_->Log("master2").find("took command: the older master is silent"), std::string::npos)
      << procs_->Log("master2");
}

// With DDS Security (governance: unauthenticated participants refused, discovery, liveliness and
// data encrypted): the mission flies, and the outsider, now ordering uav2 to land with the
// largest sequence number, neither hears the fleet nor is heard by it.
TEST_F(DistributedTest, WithDdsSecurityTheMissionFliesAndAnOutsiderIsNeitherHeardNorHears) {
  Secure();
  StartAll();
  Outsider outsider(std::stoi(domain_), static_cast<std::uint8_t>(8) /* land */, 2147483647);
  const nlohmann::json s = FinishAndSummary();
  outsider.Stop();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);
  EXPECT_EQ(outsider.heartbeats_heard(), 0);
  EXPECT_EQ(s["refused_samples"]["total"].get<long>(), 0) << s["refused_samples"].dump();  // nothing reached the checks
  for (const char* p : {"master", "uav1", "uav2", "uav3"}) EXPECT_EQ(procs_->Wait(p, 10), 0) << procs_->Log(p);
}

// A node with the fleet's identity but a vehicle's permissions may not write assignments, nor
// another vehicle's state, and a node whose permissions expired, or are signed by another
// authority, is refused at start.
TEST_F(DistributedTest, PermissionsAreEnforcedAndABadPermissionsDocumentIsRefusedAtStart) {
  Secure();
  // uav3's identity in this process: its writer of assignments is refused by the access control.
  const std::string plain = std::getenv("CYCLONEDDS_URI");
  setenv("CYCLONEDDS_URI", (plain + ",file://" + pki_ + "/uav3/security.xml").c_str(), 1);
  const dds_entity_t pp = dds_create_participant(std::stoi(domain_), nullptr, nullptr);
  ASSERT_GT(pp, 0) << "uav3's identity refused";
  EXPECT_LT(interceptor::testing::ForeignWriter(pp, &interceptor_msgs_msg_dds__TaskAssignment__desc,
                                                "rt/interceptor/task_assignment", true),
            0);
  // Its vehicle's state in its own partition, not in uav1's (the identity binds the name) nor in
  // the default one.
  const auto state_writer = [&](const char* partition) {
    dds_qos_t* q = dds_create_qos();
    if (partition) dds_qset_partition1(q, partition);
    const dds_entity_t pub = dds_create_publisher(pp, q, nullptr);
    dds_delete_qos(q);
    if (pub < 0) return pub;
    return interceptor::testing::ForeignWriter(pub, &interceptor_msgs_msg_dds__UavState__desc,
                                               "rt/interceptor/uav_state");
  };
  EXPECT_GT(state_writer("uav3"), 0);
  EXPECT_LT(state_writer("uav1"), 0);
  EXPECT_LT(state_writer(nullptr), 0);
  dds_delete(pp);
  setenv("CYCLONEDDS_URI", plain.c_str(), 1);  // the processes started below have their own

  // Expired: permissions that ended an hour ago.
  const std::string expired = dir_ + "/expired";
  const std::string make = std::string(INTERCEPTOR_SOURCE_DIR) + "/scripts/fleet-pki.sh " + expired +
                           " --nodes master --not-after $(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S) > /dev/null 2>&1";
  ASSERT_EQ(std::system(make.c_str()), 0);
  // Signed by another authority: this fleet's master with a permissions document of another fleet's.
  const std::string other = dir_ + "/other";
  ASSERT_EQ(std::system((std::string(INTERCEPTOR_SOURCE_DIR) + "/scripts/fleet-pki.sh " + other +
                         " --nodes master > /dev/null 2>&1")
                            .c_str()),
            0);
  std::filesystem::copy_file(other + "/master/permissions.p7s", pki_ + "/master/permissions.p7s",
                             std::filesystem::copy_options::overwrite_existing);
  for (const std::string& folder : {expired, pki_}) {
    pki_ = folder;
    StartMaster("master_" + std::filesystem::path(folder).filename().string());
    const std::string name = "master_" + std::filesystem::path(folder).filename().string();
    EXPECT_EQ(procs_->Wait(name, 30), 2) << procs_->Log(name);
    EXPECT_NE(procs_->Log(name).find("DDS Security refused node master"), std::string::npos) << procs_->Log(name);
  }
}

TEST_F(DistributedTest, TheNominalMissionCompletesAcrossFiveProcesses) {
  StartAll();
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty());
  EXPECT_TRUE(s["distributed"]["master_present_at_start"].get<bool>());
  // Everyone spoke; a UAV's traffic stays small (the paper's point: position and velocity only).
  for (const char* node : {"master", "uav1", "uav2", "uav3"}) {
    ASSERT_TRUE(s["distributed"]["traffic"].contains(node)) << node;
    EXPECT_LT(s["distributed"]["traffic"][node]["bytes_per_s"].get<double>(), 2000) << node;
  }
  EXPECT_FALSE(Events("allocation").empty());
  EXPECT_GT(Events("task_switch").size(), 10u);
  for (const char* p : {"master", "uav1", "uav2", "uav3"}) EXPECT_EQ(procs_->Wait(p, 10), 0) << procs_->Log(p);
}

// The link's own account: every vehicle's MAVLink clean, set-points streamed, and the bytes a
// vehicle costs each way.
void ExpectCleanMavlink(const nlohmann::json& s, const std::string& kind);

// The whole mission, every vehicle behind an emulated autopilot of `kind`: complete up to the
// grab's aim, no agent lost, every link clean.
void DistributedTest::FliesTheMissionThroughAutopilots(const std::string& kind, bool signed_links) {
  OverMavlink(kind, signed_links);
  StartAll();
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  EXPECT_TRUE(s["distributed"]["agents_lost"].empty()) << s.dump(1);
  ExpectCleanMavlink(s, kind);
}

void ExpectCleanMavlink(const nlohmann::json& s, const std::string& kind) {
  ASSERT_EQ(s["vehicle_link"]["kind"], kind) << s.dump(1);
  for (const char* uav : {"uav1", "uav2", "uav3"}) {
    const auto& l = s["vehicle_link"][uav];
    EXPECT_EQ(l["bad_frames"], 0) << uav;
    EXPECT_EQ(l["refusals"], 0) << uav;
    EXPECT_GT(l["setpoints"].get<int>(), 1000) << uav;
    std::printf("%s %s: %.0f B/s up, %.0f B/s down (simulated time)\n", kind.c_str(), uav,
                l["uplink_bytes_per_s"].get<double>(), l["downlink_bytes_per_s"].get<double>());
  }
}

// The whole mission with each vehicle behind an emulated PX4 over MAVLink 2 on UDP (each agent
// listening on its port, as on PX4 SITL's 14540 + instance); and behind ArduPilot, every link signed.
TEST_F(DistributedTest, TheMissionCompletesOverMavlinkToPx4) { FliesTheMissionThroughAutopilots("mavlink-px4"); }

// The whole mission with each vehicle an emulated PX4 on its DDS topics (rt/[px4_N/]fmu/...),
// the agents' companions on the fleet's domain.
TEST_F(DistributedTest, TheMissionCompletesOverPx4DdsTopics) { FliesTheMissionThroughAutopilots("px4-dds"); }

TEST_F(DistributedTest, TheMissionCompletesOverSignedMavlinkToArduPilot) {
  FliesTheMissionThroughAutopilots("mavlink-ardupilot", /*signed_links=*/true);
}

// uav3's link to its PX4 cut for 5 s while it pops: its agent holds and says so, the master gives
// its balloons to another a second later, and takes it back into the work when the link is back;
// the mission completes and nothing collides.
TEST_F(DistributedTest, AVehicleLinkCutFor5sHoldsTheMasterReallocatesNothingCollides) {
  WithFaults("[{at_s: 30, until_s: 35, kind: vehicle_link_loss, uav: uav3}]");
  OverMavlink("mavlink-px4");
  StartAll();
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  double lost = -1, back = -1, reallocated = -1, reassigned = -1;
  for (const auto& e : Events("vehicle_link_lost"))
    if (e["uav"] == "uav3") lost = e["t"].get<double>();
  for (const auto& e : Events("vehicle_link_back"))
    if (e["uav"] == "uav3") back = e["t"].get<double>();
  for (const auto& a : Events("allocation")) {
    if (a["reason"] == "reallocated from uav3 (vehicle link lost)") reallocated = a["t"].get<double>();
    if (a["uav"] == "uav3" && a["reason"] == "vehicle link back: its work went to another")
      reassigned = a["t"].get<double>();
  }
  EXPECT_GE(lost, 30.0);
  EXPECT_LE(lost, 30.5);
  EXPECT_GE(back, 35.0);
  EXPECT_LE(back, 35.5);
  EXPECT_GT(reallocated, lost) << procs_->Log("master");
  EXPECT_LT(reallocated, lost + 2.0);
  EXPECT_GE(reassigned, back);
  EXPECT_EQ(s["vehicle_link"]["uav3"]["offboard_losses"], 1);  // PX4's own failsafe held it
  std::printf("uav3's link cut 30-35 s: held at %.2f s, its balloons reallocated at %.2f s, back at %.2f s\n", lost,
              reallocated, back);
}

TEST_F(DistributedTest, AfterTheMasterIsKilledTheAgentsCompleteTheirRoles) {
  StartAll();
  WaitForSimTime(40);
  const double kill_t = SimTime();
  procs_->Kill9("master");
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  // Every agent noticed, and nobody was assigned anything after the kill. (kill_t is the last
  // event's time before the kill, a lower bound of the simulated time then: events are seconds
  // apart. The master is surely dead by the first agent's notice of it.)
  int noticed = 0;
  double first_notice = 1e18;
  for (const auto& e : Events("master_lost"))
    if (e["uav"] != "master") {
      ++noticed;
      first_notice = std::min(first_notice, e["t"].get<double>());
      std::printf("reaction to the master's death: %s carries on alone %.2f s (simulated) after the kill\n",
                  e["uav"].get<std::string>().c_str(), e["t"].get<double>() - kill_t);
    }
  EXPECT_EQ(noticed, 3);
  for (const auto& a : Events("allocation")) EXPECT_LT(a["t"].get<double>(), first_notice) << a.dump();
}

TEST_F(DistributedTest, AfterAnAgentIsKilledTheMasterReallocatesItsTask) {
  StartAll();
  WaitForSimTime(50);  // uav3, the popper, is popping
  const double kill_t = SimTime();
  const double kill_wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  procs_->Kill9("uav3");
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  const auto lost = s["distributed"]["agents_lost"];
  ASSERT_EQ(lost.size(), 1u) << s.dump(1);
  EXPECT_EQ(lost[0]["uav"], "uav3");
  // The reaction, for the report: the liveliness lease noticed the death (wall clock), then the
  // master's heartbeat timeout (simulated) reallocated the work.
  const double noticed_wall = lost[0]["wall_epoch_s"].get<double>() - kill_wall;
  EXPECT_LT(noticed_wall, 2.0);
  bool reallocated = false;
  for (const auto& a : Events("allocation"))
    if (a["reason"] == "reallocated from failed uav3") {
      reallocated = true;
      std::printf(
          "reaction to uav3's death: noticed by the simulator after %.2f s (wall), reallocated %.2f s "
          "(simulated) after the last step it answered\n",
          noticed_wall, a["t"].get<double>() - lost[0]["t"].get<double>());
      EXPECT_GT(a["t"].get<double>(), kill_t);
      EXPECT_LT(a["t"].get<double>(), kill_t + 6.0);  // the master's heartbeat timeout, 3 s
    }
  EXPECT_TRUE(reallocated) << procs_->Log("master");
  EXPECT_EQ(s["balloons"]["popped"], s["balloons"]["total"]) << s.dump(1);
  ExpectAGrabDecidedTheBall(s);
}

// An operator's land-all given by `order` at 30 s simulated or later (a process that gives it
// must first join the domain, and a fast simulator flies on meanwhile): every vehicle lands soon
// after the master takes it, in the zone, and nothing but landings is assigned from then on.
void DistributedTest::LandsEveryVehicleOnTheOrder(const std::function<void()>& order, const std::string& reason) {
  StartAll();
  WaitForSimTime(30);
  const double asked_t = SimTime();
  order();
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  std::set<std::string> ordered;
  double taken_t = std::numeric_limits<double>::infinity();  // the master's first landing on the order
  for (const auto& a : Events("allocation"))
    if (a["reason"].get<std::string>().find(reason) != std::string::npos) {
      ordered.insert(a["uav"].get<std::string>());
      taken_t = std::min(taken_t, a["t"].get<double>());
    }
  ASSERT_FALSE(ordered.empty()) << procs_->Log("master");
  EXPECT_GE(taken_t, asked_t);
  for (const auto& a : Events("allocation")) {
    if (a["t"].get<double>() > taken_t) {
      EXPECT_EQ(a["task"], "land") << a.dump();
    }
  }
  EXPECT_EQ(s["landed_in_zone"].get<int>(), 3) << s.dump(1);
  for (const char* k : {"uav_collisions", "crashes", "net_contacts"}) EXPECT_EQ(s["safety"][k].get<int>(), 0) << k;
  EXPECT_LT(s["sim_time_s"].get<double>(), taken_t + 60) << "not landed soon after the order";
}

TEST_F(DistributedTest, SigusrToTheMasterLandsEveryVehicleNow) {
  LandsEveryVehicleOnTheOrder([&] { procs_->Signal("master", SIGUSR1); }, "operator: land all (SIGUSR1)");
}

// `interceptor master --land-all`: a process of its own on the domain gives the order over DDS,
// and exits 0 once the master has acknowledged it.
TEST_F(DistributedTest, MasterLandAllLandsEveryVehicleNow) {
  LandsEveryVehicleOnTheOrder(
      [&] {
        auto a = Common();
        a.insert(a.begin(), {"master", "--land-all", "--wait", "20"});
        procs_->Start("operator", a);
        EXPECT_EQ(procs_->Wait("operator", 30), 0) << procs_->Log("operator");
      },
      "operator: land all (master --land-all, pid ");
}

TEST_F(DistributedTest, ARestartedMasterRebuildsItsViewFromTheAgentsAndContinues) {
  // Killed early and paced, so that the new master is back (about 5 s simulated after the agents
  // notice) before the grab, whose follow-up it assigns: the grab comes at 20-75 s, as the
  // processes' timing has it. Unpaced, a fast machine flies the whole mission while the new
  // master starts, and it has nothing left to say.
  StartAll(20);
  WaitForSimTime(5);
  procs_->Kill9("master");
  WaitForAgentEvents("master_lost", 3);  // every agent carries on alone
  const double restart_t = SimTime();
  StartMaster("master2");
  const nlohmann::json s = FinishAndSummary();
  ASSERT_FALSE(s.is_null());
  ExpectTheMissionFlownUpToTheGrabsAim(s);
  const std::string log = procs_->Log("master2");
  for (const char* u : {"uav1", "uav2", "uav3"})
    EXPECT_NE(log.find(std::string("\"uav\":\"") + u + "\""), std::string::npos) << log;
  EXPECT_NE(log.find("view rebuilt from its last status"), std::string::npos) << log;
  // The new master's word is taken: an agent switches on one of its assignments.
  bool obeyed = false;
  for (const auto& sw : Events("task_switch"))
    obeyed |= sw["t"].get<double>() > restart_t && sw["reason"].get<std::string>().rfind("master: ", 0) == 0;
  EXPECT_TRUE(obeyed) << log;
  int back = 0;
  for (const auto& e : Events("master_back")) back += e["t"].get<double>() > restart_t;
  EXPECT_EQ(back, 3);
}

}  // namespace
