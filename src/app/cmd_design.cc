// interceptor design gripper: end-effector sizing by the collision cone (the paper's Section 4.2).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/palette.h"
#include "app/plot.h"
#include "core/error.h"
#include "core/units.h"
#include "guidance/gripper_design.h"

namespace interceptor {

namespace {

constexpr double kMetresToMm = 1000.0;
constexpr double kSweepMinSpeed = 0.5;   // [m/s]
constexpr double kSweepMaxSpeed = 10.0;  // [m/s] the challenge's fastest target
constexpr int kSweepSteps = 96;
constexpr double kPaperGrabberRadius = 0.200;   // [m] Section 4.2's design value
constexpr double kSweepInterceptorSpeed = 2.0;  // [m/s] the head-on curve's, unless given: Section 4.2's example

struct DesignOptions {
  double target_speed = -1, interceptor_speed = -1, misalignment_deg = 5, range = 0.5, target_radius = -1;
  double excess_speed = 2.0;
  std::string engagement = "head-on";
  std::string sweep;
  bool json = false;
};

std::string PaperRadiusNote(const GripperDesignInput& in, const GripperDesign& d) {
  if (in.target_radius >= 0) return {};
  const double paper_r = d.balloon ? kBalloonRadiusPaperSec42 : kBallRadiusPaperSec42;
  const double paper_g = d.balloon ? std::max(0.0, d.r_eq - paper_r) : d.r_eq + paper_r;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Section 4.2 of the paper takes the %s's radius as %.0f mm; Table 1's %s of %.0f cm has a radius "
                "of %.0f mm, used here. With the paper's %.0f mm the gripper radius would be %.1f mm.",
                d.balloon ? "balloon" : "ball", paper_r * kMetresToMm, d.balloon ? "balloon" : "ball",
                2 * d.target_radius * 100, d.target_radius * kMetresToMm, paper_r * kMetresToMm, paper_g * kMetresToMm);
  return buf;
}

void Sweep(const DesignOptions& given) {
  DesignOptions o = given;
  if (o.interceptor_speed < 0) o.interceptor_speed = kSweepInterceptorSpeed;
  LinePlot plot;
  plot.title = "Least effective gripper radius (collision cone, r0 = " + std::to_string(o.range).substr(0, 4) +
               " m, misalignment " + std::to_string(static_cast<int>(o.misalignment_deg)) + " deg)";
  plot.x_label = "target speed [m/s]";
  plot.y_label = "gripper radius [mm]";
  PlotSeries head{
      "head-on, interceptor " + std::to_string(o.interceptor_speed).substr(0, 4) + " m/s", {}, {}, VehicleColor(0)},
      tail{"tail chase, interceptor = target + " + std::to_string(o.excess_speed).substr(0, 4) + " m/s",
           {},
           {},
           VehicleColor(1)};
  for (int i = 0; i <= kSweepSteps; ++i) {
    const double vt = kSweepMinSpeed + (kSweepMaxSpeed - kSweepMinSpeed) * i / kSweepSteps;
    GripperDesignInput in{vt,      o.interceptor_speed, DegToRad(o.misalignment_deg),
                          o.range, Engagement::kHeadOn, o.target_radius};
    const GripperDesign h = DesignGripper(in);
    in.engagement = Engagement::kTailChase;
    in.interceptor_speed = vt + o.excess_speed;
    const GripperDesign t = DesignGripper(in);
    if (h.status == GripperDesign::Status::kOk) {
      head.x.push_back(vt);
      head.y.push_back(h.gripper_radius * kMetresToMm);
    }
    if (t.status == GripperDesign::Status::kOk) {
      tail.x.push_back(vt);
      tail.y.push_back(t.gripper_radius * kMetresToMm);
    }
  }
  const PlotSeries paper{"the paper's chosen grabber: 200 mm",
                         {kSweepMinSpeed, kSweepMaxSpeed},
                         {kPaperGrabberRadius * kMetresToMm, kPaperGrabberRadius * kMetresToMm},
                         VehicleColor(2)};
  plot.series = {head, tail, paper};
  std::string err;
  if (!WriteLinePlotPng(plot, o.sweep, &err)) throw IoError(err);
  std::cout << "wrote " << o.sweep << "\n";
}

void Run(const DesignOptions& o) {
  if (!o.sweep.empty()) return Sweep(o);
  GripperDesignInput in;
  if (!ParseEngagement(o.engagement, in.engagement))
    throw InputError("design gripper: --engagement must be head-on, tail-chase or stationary");
  if (o.target_speed < 0 && in.engagement != Engagement::kStationary)
    throw InputError("design gripper: --target-speed is required for a moving target");
  if (o.interceptor_speed < 0) throw InputError("design gripper: --interceptor-speed is required");
  in.target_speed = in.engagement == Engagement::kStationary ? 0.0 : o.target_speed;
  in.interceptor_speed = o.interceptor_speed;
  in.misalignment = DegToRad(o.misalignment_deg);
  in.range = o.range;
  in.target_radius = o.target_radius;
  const GripperDesign d = DesignGripper(in);
  if (d.status == GripperDesign::Status::kInvalidInput) throw InputError("design gripper: " + d.reason);
  const std::string note = d.status == GripperDesign::Status::kOk ? PaperRadiusNote(in, d) : "";
  if (o.json) {
    nlohmann::json j;
    j["engagement"] = o.engagement;
    j["status"] = d.status == GripperDesign::Status::kOk ? "ok" : "not_closing";
    if (!d.reason.empty()) j["reason"] = d.reason;
    j["v_r_mps"] = d.los.v_r;
    j["v_theta_mps"] = d.los.v_theta;
    j["v_phi_mps"] = d.los.v_phi;
    j["r_eq_m"] = d.status == GripperDesign::Status::kOk ? nlohmann::json(d.r_eq) : nlohmann::json(nullptr);
    j["gripper_radius_m"] =
        d.status == GripperDesign::Status::kOk ? nlohmann::json(d.gripper_radius) : nlohmann::json(nullptr);
    j["target_radius_m"] = d.target_radius;
    j["equation"] = d.balloon ? "eqballoon" : "eqrad";
    if (!note.empty()) j["note"] = note;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("engagement %s: target %.2f m/s, interceptor %.2f m/s, misalignment %.1f deg, r0 %.2f m\n",
              o.engagement.c_str(), in.target_speed, in.interceptor_speed, o.misalignment_deg, in.range);
  std::printf("relative velocity at r0: V_r %.3f m/s (%s), V_theta %.3f m/s, V_phi %.3f m/s\n", d.los.v_r,
              d.los.v_r < 0 ? "closing" : "opening", d.los.v_theta, d.los.v_phi);
  if (d.status != GripperDesign::Status::kOk) {
    std::printf("%s\n", d.reason.c_str());
    return;
  }
  std::printf("least equivalent radius R_eq: %.1f mm (eq. virtualrad)\n", d.r_eq * kMetresToMm);
  if (d.balloon)
    std::printf("least gripper radius: %.1f mm (eq. eqballoon: R_gripper = R_eq - R_balloon, R_balloon %.0f mm)\n",
                d.gripper_radius * kMetresToMm, d.target_radius * kMetresToMm);
  else
    std::printf("least gripper radius: %.1f mm (eq. eqrad: R_gripper = R_eq + R_ball, R_ball %.0f mm)\n",
                d.gripper_radius * kMetresToMm, d.target_radius * kMetresToMm);
  if (!note.empty()) std::printf("note: %s\n", note.c_str());
}

}  // namespace

void RegisterDesignCommands(CLI::App& app) {
  CLI::App* design = app.add_subcommand("design", "Design tools");
  design->require_subcommand(1);
  auto o = std::make_shared<DesignOptions>();
  auto* g = design->add_subcommand("gripper", "Size the end effector by the collision cone (the paper's Section 4.2)");
  g->add_option("--target-speed", o->target_speed, "target speed [m/s] (not with --sweep, which varies it)")
      ->check(CLI::Range(0.0, 100.0));
  g->add_option("--interceptor-speed", o->interceptor_speed,
                "interceptor speed [m/s] (with --sweep: the head-on curve's, default 2 as in Section 4.2)")
      ->check(CLI::Range(0.0, 100.0));
  g->add_option("--misalignment-deg", o->misalignment_deg, "velocity misalignment at r0 [deg]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  g->add_option("--range", o->range, "range r0 at which the guidance must have aligned [m]")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 100.0));
  g->add_option("--engagement", o->engagement, "head-on, tail-chase or stationary")
      ->capture_default_str()
      ->check(CLI::IsMember({"head-on", "tail-chase", "stationary"}));
  g->add_option("--target-radius", o->target_radius,
                "target radius [m] (default: Table 1's physical ball 0.05 m or balloon 0.30 m)")
      ->check(CLI::Range(0.0, 10.0));
  g->add_option("--excess-speed", o->excess_speed, "with --sweep: tail-chase interceptor speed above the target [m/s]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  g->add_option("--sweep", o->sweep, "write a PNG of the gripper radius against target speed to this file");
  g->add_flag("--json", o->json, "print JSON on stdout");
  g->callback([o] { Run(*o); });
}

}  // namespace interceptor
