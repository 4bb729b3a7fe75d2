// The DDS bus and the simulator link between participants of one process, on loopback (the
// loopback configuration of config/dds/), each test on a domain of its own.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include <cmath>
#include <cstring>

#include "comms/dds_bus.h"
#include "comms/foreign_dds.h"
#include "comms/sim_link.h"

namespace interceptor {
namespace {

class DdsBusTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* src = std::getenv("INTERCEPTOR_SOURCE_DIR");
    const std::string dir = src ? src : INTERCEPTOR_SOURCE_DIR;
    setenv("CYCLONEDDS_URI", ("file://" + dir + "/config/dds/cyclonedds-loopback.xml").c_str(), 1);
  }
  // A domain per test, away from the default one (and from the other tests run in parallel).
  int Domain() const {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return 100 + static_cast<int>(std::hash<std::string>()(info->name()) % 100);
  }
  template <typename Pred>
  static bool Eventually(Pred p, double seconds = 5) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (p()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return p();
  }
};

TEST_F(DdsBusTest, MessagesArriveAddressedAsOnTheInProcessBus) {
  auto master_dom = std::make_shared<DdsDomain>(Domain(), "master");
  auto uav1_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
  auto uav2_dom = std::make_shared<DdsDomain>(Domain(), "uav2");
  DdsBus master({master_dom, false, {}}), uav1({uav1_dom, false, {}}), uav2({uav2_dom, false, {}});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery

  TaskAssignmentMsg a;
  a.uav = "uav2";
  a.seq = 3;
  a.task = TaskKind::kGrab;
  a.point_W = Vec3(1, 2, 3);
  a.reason = "path estimated";
  a.stamp = 12.5;
  master.Publish("master", "uav2", a, 12.5);
  TaskStatusMsg st;
  st.uav = "uav1";
  st.task = TaskKind::kTrack;
  st.assignment_seq = 2;
  st.event = MissionEvent::kBallDetected;
  st.grabbed = true;
  st.stamp = 12.6;
  uav1.Publish("uav1", "master", st, 12.6);

  std::vector<Envelope> at_uav2, at_master, at_uav1;
  ASSERT_TRUE(Eventually([&] {
    for (auto& e : uav2.Receive("uav2", 0)) at_uav2.push_back(e);
    for (auto& e : master.Receive("master", 0)) at_master.push_back(e);
    return !at_uav2.empty() && !at_master.empty();
  }));
  for (auto& e : uav1.Receive("uav1", 0)) at_uav1.push_back(e);
  ASSERT_TRUE(Eventually([&] {
    for (auto& e : uav2.Receive("uav2", 0)) at_uav2.push_back(e);
    return at_uav2.size() >= 2;
  }));
  // uav2 hears its assignment and uav1's status (the others act on it when the master is lost).
  ASSERT_EQ(at_uav2.size(), 2u);
  if (!std::holds_alternative<TaskAssignmentMsg>(at_uav2[0].msg)) std::swap(at_uav2[0], at_uav2[1]);
  EXPECT_EQ(std::get<TaskStatusMsg>(at_uav2[1].msg).uav, "uav1");
  const auto& got = std::get<TaskAssignmentMsg>(at_uav2[0].msg);
  EXPECT_EQ(got.seq, 3);
  EXPECT_EQ(got.task, TaskKind::kGrab);
  EXPECT_EQ(got.reason, "path estimated");
  ASSERT_TRUE(got.point_W.has_value());
  EXPECT_DOUBLE_EQ(got.point_W->y(), 2);
  EXPECT_EQ(at_uav2[0].from, "master");
  ASSERT_EQ(at_master.size(), 1u);
  const auto& s = std::get<TaskStatusMsg>(at_master[0].msg);
  EXPECT_EQ(s.event, MissionEvent::kBallDetected);
  EXPECT_FALSE(s.point_W.has_value());  // sent without one: NaN on the wire, none again
  EXPECT_TRUE(s.grabbed);
  EXPECT_FALSE(s.path_known);
  // uav1 hears neither the assignment for uav2 nor its own status.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (auto& e : uav1.Receive("uav1", 0)) at_uav1.push_back(e);
  EXPECT_TRUE(at_uav1.empty());
  EXPECT_EQ(master.sent().at("rt/interceptor/task_assignment").messages, 1);
  EXPECT_GT(master.sent().at("rt/interceptor/task_assignment").bytes, 40);
}

TEST_F(DdsBusTest, ARestartedMasterHearsEachAgentsLastStatus) {
  auto uav1_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
  DdsBus uav1({uav1_dom, false, {}});
  for (int i = 0; i < 3; ++i) {
    TaskStatusMsg st;
    st.uav = "uav1";
    st.event = i == 2 ? MissionEvent::kPopped : MissionEvent::kTaskStarted;
    st.count = i;
    st.stamp = i;
    uav1.Publish("uav1", "master", st, i);
  }
  // The master starts afterwards: the statuses are kept for it (transient local).
  auto master_dom = std::make_shared<DdsDomain>(Domain(), "master");
  DdsBus master({master_dom, false, {}});
  std::vector<Envelope> got;
  ASSERT_TRUE(Eventually([&] {
    for (auto& e : master.Receive("master", 0)) got.push_back(e);
    return got.size() >= 3;
  })) << got.size();
  EXPECT_EQ(std::get<TaskStatusMsg>(got.back().msg).event, MissionEvent::kPopped);
  EXPECT_EQ(std::get<TaskStatusMsg>(got.back().msg).count, 2);
}

TEST_F(DdsBusTest, ALostPeerIsNoticedThroughItsHeartbeatLiveliness) {
  auto master_dom = std::make_shared<DdsDomain>(Domain(), "master");
  DdsBus master({master_dom, false, {}});
  {
    auto uav1_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
    DdsBus uav1({uav1_dom, false, {}});
    uav1.Publish("uav1", "master", HeartbeatMsg{"uav1", 0}, 0);
    ASSERT_TRUE(Eventually([&] { return master.AlivePeers().count("uav1") > 0; }));
  }  // uav1 leaves
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(Eventually([&] { return master.AlivePeers().count("uav1") == 0; }));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  const auto lost = master.TakeLostPeers();
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], "uav1");
}

TEST_F(DdsBusTest, TheSimulatorLinkCarriesStatePerceptsAndSetpoints) {
  auto sim_dom = std::make_shared<DdsDomain>(Domain(), "sim");
  auto uav_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
  SimServerLink sim(sim_dom, {"uav1"});
  AgentLink agent(uav_dom, "uav1");
  // Hello until the simulator hears it.
  SetpointMsg hello;
  hello.uav = "uav1";
  std::vector<SetpointMsg> sps;
  ASSERT_TRUE(Eventually([&] {
    agent.PublishSetpoint(hello);
    for (auto& s : sim.TakeSetpoints(0.05)) sps.push_back(s);
    return !sps.empty();
  }));
  EXPECT_TRUE(sim.AliveAgents().count("uav1"));

  VehicleFeedMsg f;
  f.uav = "uav1";
  f.step = 7;
  f.t = 0.14;
  f.state.p_W = Vec3(1, 2, 3);
  f.state.airborne = true;
  Detections d;
  d.camera = "hand";
  d.t_capture = 0.12;
  d.K.fx = 640;
  d.X_WC.p = Vec3(0, 0, 5);
  Detection ball;
  ball.cls = DetectionClass::kBall;
  ball.center_px = Vec2(100.5, 200.25);
  ball.range = 7.5;
  ball.phase = BallPhase::kTrack;
  d.items.push_back(ball);
  f.percepts.push_back(d);
  sim.PublishFeed(f);
  const auto got = agent.WaitFeed(5);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->step, 7u);
  EXPECT_DOUBLE_EQ(got->state.p_W.z(), 3);
  EXPECT_TRUE(got->state.airborne);
  ASSERT_EQ(got->percepts.size(), 1u);
  EXPECT_EQ(got->percepts[0].uav, "uav1");
  EXPECT_DOUBLE_EQ(got->percepts[0].K.fx, 640);
  ASSERT_EQ(got->percepts[0].items.size(), 1u);
  EXPECT_DOUBLE_EQ(got->percepts[0].items[0].center_px.y(), 200.25);
  EXPECT_EQ(got->percepts[0].items[0].phase, BallPhase::kTrack);

  ImageMsg im;
  im.uav = "uav1";
  im.camera = "hand";
  im.step = 7;
  im.K.width = 4;
  im.K.height = 2;
  im.bgr.assign(24, 9);
  sim.PublishImage(im);
  const auto ims = agent.TakeImages(7, 1, 5);
  ASSERT_EQ(ims.size(), 1u);
  EXPECT_EQ(ims[0].bgr.size(), 24u);

  SetpointMsg sp;
  sp.uav = "uav1";
  sp.step = 7;
  sp.cmd.mode = FlightMode::kVelocity;
  sp.cmd.v_W = Vec3(0.5, 0, 0);
  sp.task = TaskKind::kTrack;
  agent.PublishSetpoint(sp);
  std::vector<SetpointMsg> back;
  ASSERT_TRUE(Eventually([&] {
    for (auto& s : sim.TakeSetpoints(0.05))
      if (s.step == 7) back.push_back(s);
    return !back.empty();
  }));
  EXPECT_EQ(back[0].task, TaskKind::kTrack);
  EXPECT_DOUBLE_EQ(back[0].cmd.v_W.x(), 0.5);
}

// A participant of someone else's: Cyclone's C API and the IDL's types, none of our node code.
class ForeignNode {
 public:
  explicit ForeignNode(int domain) : pp_(dds_create_participant(domain, nullptr, nullptr)) {}
  ~ForeignNode() { dds_delete(pp_); }
  ForeignNode(const ForeignNode&) = delete;
  ForeignNode& operator=(const ForeignNode&) = delete;
  dds_entity_t Writer(const dds_topic_descriptor_t* type, const char* topic, bool latched = false) {
    return testing::ForeignWriter(pp_, type, topic, latched);
  }

 private:
  dds_entity_t pp_;
};

long Refused(const SampleGate& g, const std::string& sender, SampleFault f) {
  const auto s = g.refused().find(sender);
  if (s == g.refused().end()) return 0;
  const auto n = s->second.find(f);
  return n == s->second.end() ? 0 : n->second;
}

TEST_F(DdsBusTest, AForeignNodesBadSamplesAreDroppedAndCountedPerSender) {
  auto sim_dom = std::make_shared<DdsDomain>(Domain(), "sim");
  auto uav_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
  auto master_dom = std::make_shared<DdsDomain>(Domain(), "master");
  SimServerLink sim(sim_dom, {"uav1"});
  AgentLink agent(uav_dom, "uav1");
  DdsBus master({master_dom, false, {}});
  ForeignNode foreign(Domain());
  const dds_entity_t setpoints =
      foreign.Writer(&interceptor_msgs_msg_dds__Setpoint__desc, "rt/interceptor/sim/setpoint");
  const dds_entity_t images = foreign.Writer(&interceptor_msgs_msg_dds__Image__desc, "rt/uav1/sim/image");
  const dds_entity_t status =
      foreign.Writer(&interceptor_msgs_msg_dds__TaskStatus__desc, "rt/interceptor/task_status", true);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // discovery

  // Set-points: a NaN velocity, a vehicle not of the fleet, a mode out of range, then a good one
  // far too fast (clamped, not refused).
  const double nan = std::nan("");
  const auto setpoint = [&](const char* uav, double vx, std::uint8_t mode, std::uint64_t step) {
    interceptor_msgs_msg_dds__Setpoint_ s{};
    s.uav = const_cast<char*>(uav);
    s.step = step;
    s.stamp = 1;
    s.mode = mode;
    s.v_w = {vx, 0, 0};
    s.takeoff_altitude = 3;
    ASSERT_EQ(dds_write(setpoints, &s), DDS_RETCODE_OK);
  };
  setpoint("uav1", nan, 0, 1);
  setpoint("uav9", 1, 0, 2);
  setpoint("uav1", 1, 77, 3);
  setpoint("uav1", 1, 0, 4);  // well-formed, but uav1 is its agent's (the hijack)
  // The agent's own, far too fast: clamped, not refused.
  SetpointMsg fast;
  fast.uav = "uav1";
  fast.step = 5;
  fast.cmd.v_W = Vec3(1e6, 0, 0);
  agent.PublishSetpoint(fast);
  std::vector<SetpointMsg> got;
  ASSERT_TRUE(Eventually([&] {
    for (auto& sp : sim.TakeSetpoints(0.05)) got.push_back(sp);
    return !got.empty() && sim.samples().refused_total() >= 4;
  }));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].step, 5u);
  EXPECT_DOUBLE_EQ(got[0].cmd.v_W.norm(), SampleBounds{}.max_speed_mps);
  EXPECT_EQ(Refused(sim.samples(), "uav1", SampleFault::kNonFinite), 1);
  EXPECT_EQ(Refused(sim.samples(), "uav9", SampleFault::kUnknownSender), 1);
  EXPECT_EQ(Refused(sim.samples(), "uav1", SampleFault::kBadEnum), 1);
  EXPECT_EQ(Refused(sim.samples(), "uav1", SampleFault::kNotOwner), 1);

  // An image whose width and height disagree with its data: refused before it is read.
  std::vector<std::uint8_t> pixels(24, 7);
  interceptor_msgs_msg_dds__Image_ im{};
  im.uav = const_cast<char*>("uav1");
  im.camera = const_cast<char*>("hand");
  im.step = 5;
  im.fx = im.fy = 100;
  im.r_wc[0] = im.r_wc[4] = im.r_wc[8] = 1;
  im.width = 640;
  im.height = 480;
  im.bgr._buffer = pixels.data();
  im.bgr._length = im.bgr._maximum = static_cast<uint32_t>(pixels.size());
  im.bgr._release = false;
  ASSERT_EQ(dds_write(images, &im), DDS_RETCODE_OK);
  im.width = 4;
  im.height = 2;
  im.step = 6;
  ASSERT_EQ(dds_write(images, &im), DDS_RETCODE_OK);
  const std::vector<ImageMsg> frames = agent.TakeImages(6, 1, 5);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].bgr.size(), 24u);
  EXPECT_EQ(Refused(agent.samples(), "uav1", SampleFault::kImageSize), 1);

  // A status with a task out of range and one with a NaN stamp, then a good one.
  const auto report = [&](std::uint8_t task, double stamp, const char* event) {
    interceptor_msgs_msg_dds__TaskStatus_ st{};
    st.uav = const_cast<char*>("uav1");
    st.task = task;
    st.event = const_cast<char*>(event);
    st.detail = const_cast<char*>("");
    st.stamp = stamp;
    st.point_w = {nan, nan, nan};
    ASSERT_EQ(dds_write(status, &st), DDS_RETCODE_OK);
  };
  report(200, 1, "ball_detected");
  report(0, nan, "ball_detected");
  report(0, 2, "no_such_event");
  report(3, 3, "ball_detected");
  std::vector<Envelope> heard;
  ASSERT_TRUE(Eventually([&] {
    for (auto& e : master.Receive("master", 0)) heard.push_back(e);
    return !heard.empty() && master.samples().refused_total() >= 3;
  }));
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_EQ(std::get<TaskStatusMsg>(heard[0].msg).task, TaskKind::kTrack);
  EXPECT_EQ(Refused(master.samples(), "uav1", SampleFault::kBadEnum), 2);
  EXPECT_EQ(Refused(master.samples(), "uav1", SampleFault::kNonFinite), 1);
}

// One owner per name: a second participant under a live agent's name (a second agent of the
// vehicle, a hijacker, the remote kill's writer opened and closed) is neither obeyed nor counted
// alive or lost; the owner's loss is a loss, and the name is free for the next agent.
TEST_F(DdsBusTest, ASecondParticipantUnderAnOwnedNameIsNeitherObeyedNorLost) {
  auto sim_dom = std::make_shared<DdsDomain>(Domain(), "sim");
  SimServerLink sim(sim_dom, {"uav1", "uav2"});
  auto master_dom = std::make_shared<DdsDomain>(Domain(), "master");
  DdsBus master({master_dom, false, {}});
  auto uav2_dom = std::make_shared<DdsDomain>(Domain(), "uav2");
  AgentLink uav2(uav2_dom, "uav2");
  DdsBus uav2_bus({uav2_dom, false, {}});
  std::unique_ptr<AgentLink> owner;
  std::shared_ptr<DdsDomain> uav1_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
  owner = std::make_unique<AgentLink>(uav1_dom, "uav1");
  ASSERT_TRUE(Eventually([&] { return sim.AliveAgents() == std::set<std::string>{"uav1", "uav2"}; }));
  ASSERT_TRUE(Eventually([&] { return master.AlivePeers().count("uav2") > 0; }));
  {
    // The second: its set-points and its bus samples under uav2's name are refused.
    auto second_dom = std::make_shared<DdsDomain>(Domain(), "uav2");
    AgentLink second(second_dom, "uav2");
    DdsBus second_bus({second_dom, false, {}});
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery
    SetpointMsg sp;
    sp.uav = "uav2";
    sp.step = 7;
    second.PublishSetpoint(sp);
    UavStateMsg st;
    st.uav = "uav2";
    second_bus.Publish("uav2", "", st, 0);
    ASSERT_TRUE(Eventually([&] {
      for (const auto& got : sim.TakeSetpoints(0.05)) EXPECT_NE(got.step, 7u);
      for (const auto& e : master.Receive("master", 0)) ADD_FAILURE() << "heard " << e.from;
      return Refused(sim.samples(), "uav2", SampleFault::kNotOwner) == 1 &&
             Refused(master.samples(), "uav2", SampleFault::kNotOwner) == 1;
    }));
  }
  // The second gone: no loss of uav2, which lives on.
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  EXPECT_TRUE(sim.TakeLostAgents().empty());
  EXPECT_TRUE(master.TakeLostPeers().empty());
  EXPECT_EQ(sim.AliveAgents(), (std::set<std::string>{"uav1", "uav2"}));
  SetpointMsg sp;
  sp.uav = "uav2";
  sp.step = 8;
  uav2.PublishSetpoint(sp);
  std::vector<SetpointMsg> got;
  ASSERT_TRUE(Eventually([&] {
    for (auto& x : sim.TakeSetpoints(0.05)) got.push_back(x);
    return !got.empty();
  }));
  EXPECT_EQ(got[0].step, 8u);
  // The owner of uav1 gone: a loss, and the next agent of uav1 owns it.
  owner.reset();
  uav1_dom.reset();
  ASSERT_TRUE(Eventually([&] { return !sim.TakeLostAgents().empty(); }));
  uav1_dom = std::make_shared<DdsDomain>(Domain(), "uav1");
  owner = std::make_unique<AgentLink>(uav1_dom, "uav1");
  ASSERT_TRUE(Eventually([&] { return sim.AliveAgents().count("uav1") > 0; }));
  sp.uav = "uav1";
  sp.step = 9;
  owner->PublishSetpoint(sp);
  got.clear();
  ASSERT_TRUE(Eventually([&] {
    for (auto& x : sim.TakeSetpoints(0.05)) got.push_back(x);
    return !got.empty();
  }));
  EXPECT_EQ(got[0].step, 9u);
}

// A partitioned bus (as with DDS Security, whose permissions give each identity its own name's
// partition): a sample is its writer's partition's, whatever name it claims. uav3's writer,
// claiming uav1 before uav1 has spoken, is refused; uav1's own is heard.
TEST_F(DdsBusTest, OnAPartitionedBusASampleIsItsWritersPartitionsWhateverItClaims) {
  const std::vector<std::string> fleet = {"master", "uav1", "uav2", "uav3"};
  auto master_dom = std::make_shared<DdsDomain>(Domain(), "master", /*partitioned=*/true);
  auto uav1_dom = std::make_shared<DdsDomain>(Domain(), "uav1", /*partitioned=*/true);
  DdsBus master({master_dom, false, fleet});
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, "uav3");
  const dds_entity_t pp = dds_create_participant(Domain(), nullptr, nullptr);
  const dds_entity_t pub = dds_create_publisher(pp, q, nullptr);
  dds_delete_qos(q);
  const dds_entity_t w =
      testing::ForeignWriter(pub, &interceptor_msgs_msg_dds__UavState__desc, "rt/interceptor/uav_state");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery
  interceptor_msgs_msg_dds__UavState_ st{};
  st.uav = const_cast<char*>("uav1");
  ASSERT_EQ(dds_write(w, &st), DDS_RETCODE_OK);
  ASSERT_TRUE(Eventually([&] {
    for (const auto& e : master.Receive("master", 0)) ADD_FAILURE() << "heard " << e.from;
    return Refused(master.samples(), "uav1", SampleFault::kNotOwner) == 1;
  }));
  DdsBus uav1({uav1_dom, false, fleet});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  UavStateMsg mine;
  mine.uav = "uav1";
  uav1.Publish("uav1", "", mine, 0);
  std::vector<Envelope> heard;
  ASSERT_TRUE(Eventually([&] {
    for (auto& e : master.Receive("master", 0)) heard.push_back(e);
    return !heard.empty();
  }));
  EXPECT_EQ(heard[0].from, "uav1");
  dds_delete(pp);
}

}  // namespace
}  // namespace interceptor
