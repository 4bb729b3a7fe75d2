// The manipulator's serial line over a pseudo-terminal pair: our link (devices/manipulator_link.h)
// at one end, at the other a controller emulator written here from the protocol's table, apart
// from the link's code (as hardware/manipulator/manipulator.ino is): the handshake, the
// set-points and the switches, a garbled line, a dead controller, a silent companion, a
// controller of another version.
#include "devices/manipulator_link.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>

#include "core/error.h"
#include "devices/controller_emulator.h"

namespace interceptor::devices {
namespace {

class ManipulatorLine : public ::testing::Test {
 protected:
  void Open(int version = kManipulatorProtocolVersion) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master_, 0);
    ASSERT_EQ(grantpt(master_), 0);
    ASSERT_EQ(unlockpt(master_), 0);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    link_ = ManipulatorLink::OpenSerial(ptsname(master_), 115200);
    controller_ = std::make_unique<testing::ControllerEmulator>(master_, version);
    t0_ = std::chrono::steady_clock::now();
  }
  void TearDown() override {
    link_.reset();
    if (master_ >= 0) close(master_);
  }
  double Now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  // Both ends every 10 ms until `done` or `seconds` pass; the time it took.
  double Run(double seconds, const std::function<bool()>& done, bool companion_speaks = true) {
    const double start = Now();
    while (Now() - start < seconds && !done()) {
      if (companion_speaks) link_->Step(Now(), extend_, needles_);
      controller_->Step(Now());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return Now() - start;
  }
  int master_ = -1;
  std::unique_ptr<ManipulatorLink> link_;
  std::unique_ptr<testing::ControllerEmulator> controller_;
  std::chrono::steady_clock::time_point t0_;
  bool extend_ = false, needles_ = false;
};

TEST_F(ManipulatorLine, TheHandshakeThenTheArmAndTheSwitchesGoBothWays) {
  Open();
  Run(2, [&] { return link_->alive(Now()); });
  ASSERT_TRUE(link_->alive(Now())) << ToString(link_->status(Now()));
  EXPECT_EQ(link_->firmware(), "emulator-0.1");
  extend_ = needles_ = true;
  Run(2, [&] { return link_->arm_extended(Now()); });
  EXPECT_TRUE(link_->arm_extended(Now()));
  EXPECT_TRUE(link_->state().needles_armed);
  EXPECT_FALSE(link_->limit_switch(Now()));
  controller_->b_ = true;  // the ball in the basket
  Run(1, [&] { return link_->limit_switch(Now()); });
  EXPECT_TRUE(link_->limit_switch(Now()));
  extend_ = false;
  Run(2, [&] { return link_->state().arm_percent == 0; });
  EXPECT_EQ(link_->state().arm_percent, 0);
  EXPECT_EQ(controller_->garbled_, 0);
  EXPECT_EQ(link_->counts().rejected, 0);
}

TEST_F(ManipulatorLine, AGarbledLineIsRejectedAndCountedAndTheNextOneTaken) {
  Open();
  Run(2, [&] { return link_->alive(Now()); });
  controller_->Raw("$STATE,100,1,1,1*00\r\n");  // a wrong checksum
  controller_->Raw("STATE,100,1,1,1*3C\r\n");   // no start
  controller_->Raw("$STATE,1");                 // cut by noise ...
  controller_->Raw("\x07\x1b garbage\r\n");     // ... and the line ends in garbage
  controller_->Send("STATE,100,1,1,1,7");       // well formed, one field too many
  Run(0.03, [] { return false; });
  EXPECT_EQ(link_->counts().rejected, 3);
  EXPECT_EQ(link_->counts().unexpected, 1);
  EXPECT_FALSE(link_->state().switch_a);  // none of them was taken
  controller_->a_ = true;
  Run(1, [&] { return link_->limit_switch(Now()); });
  EXPECT_TRUE(link_->limit_switch(Now()));
}

TEST_F(ManipulatorLine, ADeadControllerIsNoticedWithinASecondAndItsSwitchesNoLongerCount) {
  Open();
  Run(2, [&] { return link_->alive(Now()); });
  controller_->a_ = true;
  Run(1, [&] { return link_->limit_switch(Now()); });
  ASSERT_TRUE(link_->limit_switch(Now()));
  controller_->silent_ = true;
  const double noticed = Run(3, [&] { return !link_->alive(Now()); });
  EXPECT_EQ(link_->status(Now()), ManipulatorStatus::kDead);
  EXPECT_LE(noticed, kManipulatorSilence_s + 0.5);  // the protocol's second, and the 10 ms ticks on a loaded machine
  EXPECT_FALSE(link_->limit_switch(Now()));
  std::printf("the dead controller noticed after %.2f s\n", noticed);
  controller_->silent_ = false;  // back: counted again
  Run(1, [&] { return link_->alive(Now()); });
  EXPECT_TRUE(link_->limit_switch(Now()));
}

TEST_F(ManipulatorLine, TheControllerRetractsTheArmWhenTheCompanionFallsSilent) {
  Open();
  extend_ = true;
  Run(3, [&] { return link_->arm_extended(Now()); });
  ASSERT_EQ(controller_->arm_, 100);
  const double retracted = Run(
      3, [&] { return controller_->arm_ == 0; }, /*companion_speaks=*/false);
  EXPECT_TRUE(controller_->retracted_on_silence_);
  EXPECT_LT(retracted, 1.0 + 0.5);
}

TEST_F(ManipulatorLine, AControllerOfAnotherVersionGetsNoCommands) {
  Open(/*version=*/2);
  extend_ = true;
  Run(1, [] { return false; });
  EXPECT_EQ(link_->status(Now()), ManipulatorStatus::kVersionMismatch);
  EXPECT_EQ(link_->controller_version(), 2);
  EXPECT_EQ(controller_->arm_setpoint_, 0);
}

TEST(ManipulatorEndpoint, ParsedOrRefusedWithWhy) {
  EXPECT_EQ(ManipulatorLink::ParseEndpoint("serial:/dev/ttyACM0:115200"),
            (std::pair<std::string, int>{"/dev/ttyACM0", 115200}));
  EXPECT_THROW(ManipulatorLink::ParseEndpoint("/dev/ttyACM0"), InputError);
  EXPECT_THROW(ManipulatorLink::ParseEndpoint("serial:/dev/ttyACM0:12345"), InputError);
  EXPECT_THROW(ManipulatorLink::OpenSerial("/nonexistent/tty", 115200), InputError);
}

TEST(ManipulatorProtocol, LinesAreChecksummedAndBoundedInLength) {
  EXPECT_EQ(EncodeLine("HB,7"), "$HB,7*11\r\n");
  LineParser p;
  std::vector<std::string> bodies;
  p.Feed(EncodeLine("ARM,1") + std::string(200, 'x') + "\n" + EncodeLine("NEEDLES,0"), bodies);
  EXPECT_EQ(bodies, (std::vector<std::string>{"ARM,1", "NEEDLES,0"}));
  EXPECT_EQ(p.rejected(), 1);
  EXPECT_EQ(p.last_fault(), LineFault::kTooLong);
  EXPECT_EQ(Fields("STATE,1,,0"), (std::vector<std::string>{"STATE", "1", "", "0"}));
}

}  // namespace
}  // namespace interceptor::devices
