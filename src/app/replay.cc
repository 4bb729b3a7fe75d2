#include "app/replay.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "app/base64.h"
#include "app/palette.h"
#include "msgs/vocabulary.h"

namespace interceptor {

namespace {

// Positions to the centimetre and angles to the milliradian keep the page small; the replay
// draws nothing finer.
double Cm(double v) { return std::round(v * 100) / 100; }
double Mrad(double v) { return std::round(v * 1000) / 1000; }

nlohmann::json Flat(const std::vector<Vec3>& points) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec3& p : points) a.push_back(Cm(p.x())), a.push_back(Cm(p.y())), a.push_back(Cm(p.z()));
  return a;
}

// A track: its sample times and positions (flat x, y, z), and for vehicles yaw and task index.
nlohmann::json Track(const std::vector<TelemetrySample>& samples, bool vehicle) {
  nlohmann::json t = nlohmann::json::array(), p = nlohmann::json::array(), yaw = nlohmann::json::array(),
                 task = nlohmann::json::array();
  for (const TelemetrySample& s : samples) {
    t.push_back(s.t);
    p.push_back(Cm(s.p_W.x())), p.push_back(Cm(s.p_W.y())), p.push_back(Cm(s.p_W.z()));
    if (!vehicle) continue;
    yaw.push_back(Mrad(s.yaw));
    const auto k = ParseTaskKind(s.task);
    task.push_back(static_cast<int>(k.value_or(TaskKind::kIdle)));
  }
  nlohmann::json j = {{"t", t}, {"p", p}};
  if (vehicle) j["yaw"] = yaw, j["task"] = task;
  return j;
}

nlohmann::json Arena(const Scenario& s) {
  const Pose X_WA = s.arena.X_WA();
  const TakeoffZone& z = s.arena.takeoff_zone;
  const Vec3 zone_W = X_WA.apply(Vec3(z.center.x(), z.center.y(), 0));
  return {{"size", {s.arena.size.x(), s.arena.size.y(), s.arena.size.z()}},
          {"center", {Cm(X_WA.p.x()), Cm(X_WA.p.y()), Cm(X_WA.p.z())}},
          {"yaw", Mrad(std::atan2(X_WA.R(1, 0), X_WA.R(0, 0)))},
          {"zone", {{"center", {Cm(zone_W.x()), Cm(zone_W.y())}}, {"size", {z.size.x(), z.size.y()}}}}};
}

nlohmann::json Balloons(const Scenario& s, const std::vector<nlohmann::json>& events) {
  const std::vector<Vec3> balloons_W = BalloonsW(s);
  const std::vector<std::optional<double>> burst = BurstTimes(events, balloons_W.size());
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < balloons_W.size(); ++i) {
    const Vec3& p = balloons_W[i];
    out.push_back({{"p", {Cm(p.x()), Cm(p.y()), Cm(p.z())}},
                   {"burst_t", burst[i] ? nlohmann::json(*burst[i]) : nlohmann::json(nullptr)}});
  }
  return {{"diameter", s.balloons.diameter}, {"items", out}};
}

nlohmann::json Vehicles(const ReplayInputs& in, const std::map<std::string, double>& deaths) {
  const Scenario& s = in.scenario;
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    const UavConfig& u = s.uavs[i];
    const auto it = in.telemetry.find(u.id);
    if (it == in.telemetry.end()) continue;
    nlohmann::json v = Track(it->second, true);
    v["id"] = u.id;
    v["role"] = ToString(u.role);
    v["color"] = Hex(VehicleColor(i));
    const auto d = deaths.find(u.id);
    v["dead_t"] = d == deaths.end() ? nlohmann::json(nullptr) : nlohmann::json(d->second);
    out.push_back(std::move(v));
  }
  return out;
}

// The cameras each vehicle carries, as the replay draws their views: field of view, aspect, tilt.
nlohmann::json Cameras(const CamerasConfig& c) {
  const auto one = [](const CameraConfig& k) {
    return nlohmann::json{
        {"hfov", k.hfov}, {"aspect", static_cast<double>(k.width) / k.height}, {"tilt_down", k.tilt_down}};
  };
  return {{"hand", one(c.hand)}, {"gimbal", one(c.gimbal)}, {"down", one(c.down)}};
}

nlohmann::json Events(const std::vector<nlohmann::json>& events) {
  static const char* kMark[] = {"none", "capture", "pop", "fault", "safety"};
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : events) {
    const std::string kind = e.value("kind", "");
    if (kind == "path_fit" || kind == "task_switch") continue;  // many; the tasks are the timeline's colours
    const EventMark m = EventMarkOf(kind);
    out.push_back({{"t", e.value("t", 0.0)},
                   {"uav", e.value("uav", "")},
                   {"text", EventText(e)},
                   {"mark", kMark[static_cast<int>(m)]},
                   {"color", Hex(MarkColor(m))}});
  }
  return out;
}

}  // namespace

std::map<std::string, std::vector<TelemetrySample>> ReadTelemetry(const std::string& path) {
  std::map<std::string, std::vector<TelemetrySample>> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header: t,id,x,y,z,vx,vy,vz,yaw,task
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[10];
    for (auto& x : f) std::getline(ss, x, ',');
    try {
      TelemetrySample s;
      s.t = std::stod(f[0]);
      s.p_W = {std::stod(f[2]), std::stod(f[3]), std::stod(f[4])};
      s.v_W = {std::stod(f[5]), std::stod(f[6]), std::stod(f[7])};
      s.yaw = std::stod(f[8]);
      s.task = f[9];
      out[f[1]].push_back(std::move(s));
    } catch (const std::exception&) {
      continue;  // a partial last line
    }
  }
  return out;
}

std::vector<nlohmann::json> ReadEvents(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object()) out.push_back(std::move(j));
  }
  return out;
}

std::vector<Vec3> BalloonsW(const Scenario& s) {
  const Pose X_WA = s.arena.X_WA();
  std::vector<Vec3> out;
  for (const Vec2& b : s.balloons.positions) out.push_back(X_WA.apply(Vec3(b.x(), b.y(), s.balloons.pole_height)));
  return out;
}

std::vector<std::optional<double>> BurstTimes(const std::vector<nlohmann::json>& events, std::size_t balloons) {
  std::vector<std::optional<double>> out(balloons);
  for (const auto& e : events)
    if (e.value("kind", "") == "balloon_burst") {
      const int i = e.value("balloon", -1);
      if (i >= 0 && i < static_cast<int>(out.size()) && !out[i]) out[i] = e.value("t", 0.0);
    }
  return out;
}

std::vector<Vec3> ArenaOutlineW(const Scenario& s) {
  const Pose X_WA = s.arena.X_WA();
  const Vec3 h = s.arena.size / 2;
  std::vector<Vec3> out;
  for (const Vec2& c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1)})
    out.push_back(X_WA.apply(Vec3(c.x() * h.x(), c.y() * h.y(), 0)));
  return out;
}

std::map<std::string, double> DeathTimes(const std::vector<nlohmann::json>& events) {
  std::map<std::string, double> out;
  for (const auto& e : events) {
    const std::string kind = e.value("kind", ""), uav = e.value("uav", "");
    const bool dies = kind == "crash" || (kind == "fault" && e.value("fault", "") == "dead");
    if (dies && !uav.empty() && !out.count(uav)) out[uav] = e.value("t", 0.0);
  }
  return out;
}

nlohmann::json ReplayData(const ReplayInputs& in) {
  const std::map<std::string, double> deaths = DeathTimes(in.events);
  double end_s = 0;
  for (const auto& [id, v] : in.telemetry)
    if (!v.empty()) end_s = std::max(end_s, v.back().t);
  nlohmann::json tasks = nlohmann::json::array();
  for (int k = 0; k <= static_cast<int>(kLastTaskKind); ++k)
    tasks.push_back(
        {{"name", ToString(static_cast<TaskKind>(k))}, {"color", Hex(TaskColor(static_cast<TaskKind>(k)))}});
  nlohmann::json fits = nlohmann::json::array();
  for (const FittedPath& f : in.fits) fits.push_back({{"uav", f.uav}, {"p", Flat(f.points_W)}});
  nlohmann::json stills = nlohmann::json::array();
  for (const CameraStill& c : in.stills)
    stills.push_back(
        {{"uav", c.uav}, {"camera", c.camera}, {"t", c.t}, {"src", "data:image/jpeg;base64," + Base64(c.jpeg)}});
  nlohmann::json j = {
      {"end_s", end_s},
      {"arena", Arena(in.scenario)},
      {"balloons", Balloons(in.scenario, in.events)},
      {"tasks", tasks},
      {"vehicles", Vehicles(in, deaths)},
      {"fits", fits},
      {"events", Events(in.events)},
      {"stills", stills},
      {"cameras", Cameras(in.scenario.cameras)},
      {"tether_m", in.scenario.target.ball.tether},
      {"colors",
       {{"ball", Hex(ClassColor(DetectionClass::kBall))}, {"balloon", Hex(ClassColor(DetectionClass::kBalloon))}}}};
  for (const char* id : {"target", "ball"}) {
    const auto it = in.telemetry.find(id);
    j[id] = it == in.telemetry.end() ? nlohmann::json(nullptr) : Track(it->second, false);
  }
  return j;
}

}  // namespace interceptor
