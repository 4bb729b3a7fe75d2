// interceptor master, interceptor agent --uav ID (and `sim --serve`, in cmd_sim.cc): the
// distributed mode's processes.
#include <cstdlib>
#include <iostream>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/distributed.h"
#include "core/error.h"
#include "core/scenario.h"

namespace interceptor {

namespace {
struct ProcessCliOptions {
  std::string scenario, uav, perception = "oracle", guidance = "standoff", uav_model, vehicle = "sim", vehicle_key,
                             manipulator = "sim", cameras, calibrations;
  long long seed = -1;
  double duration = -1;
  bool no_sac = false, land_all = false;
  double wait_s = 10;
  DdsOptions dds;
};

Scenario LoadFor(const ProcessCliOptions& o) {
  Scenario s = o.scenario.empty() ? LoadDefaultScenario() : LoadScenarioFromFile(o.scenario);
  if (o.seed >= 0) s.seed = static_cast<std::uint64_t>(o.seed);
  if (o.duration > 0) s.duration = o.duration;
  return s;
}

void AddCommon(CLI::App* c, ProcessCliOptions& o) {
  c->add_option("--scenario", o.scenario,
                "scenario YAML (default: the embedded challenge1); the same for every process");
  c->add_option("--seed", o.seed, "override the scenario's seed")->check(SeedCheck());
  c->add_option("--duration", o.duration, "override the scenario's duration [s]")->check(DurationCheck());
  c->add_option("--domain", o.dds.domain, "DDS domain id (default: the configuration's, else 0)")->check(DomainCheck());
  c->add_option("--dds-config", o.dds.config,
                "Cyclone DDS XML configuration (e.g. config/dds/cyclonedds-loopback.xml)");
  c->add_option("--secure", o.dds.secure,
                "DDS Security: the folder scripts/fleet-pki.sh made (this node's identity and permissions)");
  c->add_option("--link-domain", o.dds.link_domain,
                "agent: the simulator's lockstep link on this DDS domain, apart from the fleet's (its own "
                "network in the configuration)")
      ->check(DomainCheck());
}
}  // namespace

void RegisterDistributedCommands(CLI::App& app) {
  auto m = std::make_shared<ProcessCliOptions>();
  CLI::App* master =
      app.add_subcommand("master", "Distributed mode: the master of the Operation Management System, over DDS");
  AddCommon(master, *m);
  master->add_flag("--land-all", m->land_all,
                   "do not run a master: order the one running on the domain to land every vehicle now, whatever "
                   "its task (as kill -USR1 to it does); exit 0 once it acknowledged, 1 if none did within --wait");
  master->add_option("--wait", m->wait_s, "--land-all: seconds to wait for the master")
      ->capture_default_str()
      ->check(SecondsCheck(3600, "a wait"));
  master->callback([m] {
    if (!m->land_all) return RunMasterProcess(LoadFor(*m), {m->dds});
    if (!SendLandAll({m->dds}, m->wait_s)) {
      std::cerr << "master --land-all: no master acknowledged the order within " << m->wait_s << " s\n";
      std::exit(1);
    }
    std::cout << "master --land-all: the master has the order\n";
  });

  auto a = std::make_shared<ProcessCliOptions>();
  CLI::App* agent = app.add_subcommand("agent", "Distributed mode: one UAV's onboard loop, over DDS");
  AddCommon(agent, *a);
  agent->add_option("--uav", a->uav, "the UAV id in the scenario")->required();
  agent
      ->add_option("--perception", a->perception,
                   "oracle (the simulator's detections) or camera (its frames, perceived here)")
      ->capture_default_str();
  agent->add_option("--guidance", a->guidance, "pursuit (the paper's Algorithm 2) or standoff (ours)")
      ->capture_default_str();
  agent->add_option("--uav-model", a->uav_model, "camera mode: a YOLO model for the UAV detector");
  agent->add_flag("--no-sac", a->no_sac, "fly without the adaptive add-on (Algorithm 4)");
  agent
      ->add_option("--vehicle", a->vehicle,
                   "where the vehicle is: sim (the simulator's feed), mavlink:udpin://HOST:PORT, "
                   "mavlink:udp://HOST:PORT, mavlink:serial:DEVICE:BAUD")
      ->capture_default_str();
  agent->add_option("--vehicle-key", a->vehicle_key, "a MAVLink 2 signing key file (64 hex digits): sign the link");
  agent
      ->add_option("--manipulator", a->manipulator,
                   "the arm and gripper controller: sim (the simulator's) or serial:DEVICE:BAUD (the serial line "
                   "protocol of the README's manipulator table)")
      ->capture_default_str();
  agent->add_option("--camera", a->cameras,
                    "camera mode: hand=SOURCE[,gimbal=SOURCE][,down=SOURCE], each read through OpenCV's "
                    "VideoCapture: a V4L2 device, a GStreamer pipeline, an RTSP URL or a video file (sim --serve "
                    "--cameras gstreamer writes its own in RUN/devices/<uav>.args)");
  agent->add_option("--calibration", a->calibrations,
                    "hand=FILE[,gimbal=FILE][,down=FILE]: OpenCV calibration files (interceptor camera calibrate) "
                    "for --camera's cameras; without one, the scenario's ideal camera");
  agent->callback([a] {
    AgentProcessOptions o;
    o.dds = a->dds;
    o.uav = a->uav;
    o.perception = ParsePerceptionMode(a->perception, "agent");
    o.uav_model = a->uav_model;
    o.adaptive_control = !a->no_sac;
    o.vehicle = a->vehicle;
    o.vehicle_key = a->vehicle_key;
    o.manipulator = a->manipulator;
    o.cameras = a->cameras;
    o.calibrations = a->calibrations;
    if (!ParseGrabStrategy(a->guidance, o.strategy)) throw InputError("agent: --guidance must be pursuit or standoff");
    RunAgentProcess(LoadFor(*a), o);
  });
}

}  // namespace interceptor
