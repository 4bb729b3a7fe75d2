// The simulator's end of the manipulator's serial line (devices/manipulator_controller.h) against
// the companion's (devices/manipulator_link.h) over the pseudo-terminal it makes: the handshake,
// the set-points one way and the switches the other, a silent companion.
#include "devices/manipulator_controller.h"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>

#include "devices/manipulator_link.h"

namespace interceptor::devices {
namespace {

class SimulatedController : public ::testing::Test {
 protected:
  void SetUp() override {
    controller_ = ManipulatorController::OnPseudoTerminal("sim-1");
    link_ = ManipulatorLink::OpenSerial(controller_->device(), 115200);
    t0_ = std::chrono::steady_clock::now();
  }
  double Now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  // Both ends every 10 ms until `done` or `seconds` pass; the arm follows its set-point at once.
  void Run(double seconds, const std::function<bool()>& done, bool companion_speaks = true) {
    const double start = Now();
    while (Now() - start < seconds && !done()) {
      if (companion_speaks) link_->Step(Now(), extend_, needles_);
      in_.arm_percent = controller_->extend_arm() ? 100 : 0;
      controller_->Step(Now(), in_);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::unique_ptr<ManipulatorController> controller_;
  std::unique_ptr<ManipulatorLink> link_;
  std::chrono::steady_clock::time_point t0_;
  ControllerInputs in_;
  bool extend_ = false, needles_ = false;
};

TEST_F(SimulatedController, TheCompanionDrivesTheArmAndReadsTheBasket) {
  EXPECT_FALSE(controller_->device().empty());
  Run(2, [&] { return link_->alive(Now()); });
  ASSERT_TRUE(link_->alive(Now())) << ToString(link_->status(Now()));
  EXPECT_EQ(link_->firmware(), "sim-1");
  EXPECT_TRUE(controller_->connected());
  extend_ = needles_ = true;
  Run(2, [&] { return link_->arm_extended(Now()) && link_->state().needles_armed; });
  EXPECT_TRUE(controller_->extend_arm());
  EXPECT_TRUE(link_->arm_extended(Now()));
  EXPECT_TRUE(link_->state().needles_armed);
  in_.switch_a = true;  // the ball in the basket
  Run(1, [&] { return link_->limit_switch(Now()); });
  EXPECT_TRUE(link_->limit_switch(Now()));
  EXPECT_EQ(link_->counts().rejected + link_->counts().unexpected, 0);
  EXPECT_EQ(controller_->counts().rejected + controller_->counts().unexpected, 0);
}

TEST_F(SimulatedController, ASilentCompanionsArmIsRetractedAndItsNeedlesDisarmed) {
  Run(2, [&] { return link_->alive(Now()); });
  extend_ = needles_ = true;
  Run(2, [&] { return controller_->extend_arm() && controller_->needles_armed(); });
  ASSERT_TRUE(controller_->extend_arm());
  const double silent_from = Now();
  Run(
      3, [&] { return !controller_->extend_arm(); }, /*companion_speaks=*/false);
  EXPECT_FALSE(controller_->extend_arm());
  EXPECT_FALSE(controller_->needles_armed());
  EXPECT_EQ(controller_->counts().silences, 1);
  EXPECT_GE(Now() - silent_from, kManipulatorSilence_s - 0.25);  // not before the silence
}

}  // namespace
}  // namespace interceptor::devices
