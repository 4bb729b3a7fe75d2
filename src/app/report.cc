#include "app/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/base64.h"
#include "app/html_page.h"
#include "app/failure_taxonomy.h"
#include "app/invocation.h"
#include "app/palette.h"
#include "app/people_text.h"
#include "app/plot.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/units.h"

namespace interceptor {

namespace embedded {
// cmake/EmbedText.cmake, from src/app/report/ and tools/report/node_modules/three.
extern const std::string_view kReportTemplate;
extern const std::string_view kReplayJs;
extern const std::string_view kThreeJs;
extern const std::string_view kOrbitControlsJs;
}  // namespace embedded

namespace {

using Tracks = std::map<std::string, std::vector<TelemetrySample>>;
namespace mu = kainjow::mustache;

constexpr double kTimelineBar = 0.3;  // a task's bar in the timeline: its half height, in rows

// A marked event with where it happened: a pop at its balloon, the capture at the ball, a
// vehicle's fault or safety event at that vehicle.
struct Marked {
  double t;
  EventMark mark;
  Vec3 p_W;
};

const char* MarkName(EventMark m) {
  switch (m) {
    case EventMark::kNone: return "";
    case EventMark::kCapture: return "ball caught";
    case EventMark::kPop: return "balloon burst";
    case EventMark::kFault: return "fault";
    case EventMark::kSafety: return "safety event";
  }
  return "";
}

const TelemetrySample* SampleAt(const std::vector<TelemetrySample>& v, double t) {
  if (v.empty()) return nullptr;
  const auto it = std::lower_bound(v.begin(), v.end(), t, [](const TelemetrySample& s, double x) { return s.t < x; });
  return it == v.end() ? &v.back() : &*it;
}

class RunReport {
 public:
  RunReport(const std::string& dir, const Scenario& s, const ReportInputs& in)
      : dir_(dir),
        s_(s),
        in_(in),
        tel_(ReadTelemetry(dir + "/telemetry.csv")),
        events_(ReadEvents(dir + "/events.jsonl")),
        deaths_(DeathTimes(events_)),
        balloons_W_(BalloonsW(s)) {
    for (const auto& e : events_) {
      const EventMark m = EventMarkOf(e.value("kind", ""));
      if (m == EventMark::kNone) continue;
      marked_.push_back({e.value("t", 0.0), m, WhereOf(e, m)});
    }
  }

  std::vector<std::string> Write() {
    std::filesystem::create_directories(dir_ + "/plots");
    Trajectories();
    Trajectories3d();
    Timeline();
    GrabEngagement();
    PathFitPlot();
    Pops();
    Page();
    written_.push_back(dir_ + "/report.html");
    return written_;
  }

 private:
  Vec3 WhereOf(const nlohmann::json& e, EventMark m) const {
    const double t = e.value("t", 0.0);
    if (m == EventMark::kPop) {
      const int i = e.value("balloon", -1);
      if (i >= 0 && i < static_cast<int>(balloons_W_.size())) return balloons_W_[i];
    }
    const std::string id = m == EventMark::kCapture ? "ball" : e.value("uav", "");
    const auto it = tel_.find(id);
    const TelemetrySample* a = it == tel_.end() ? nullptr : SampleAt(it->second, t);
    return a ? a->p_W : Vec3(NAN, NAN, NAN);
  }
  std::vector<std::string> VehicleIds() const {
    std::vector<std::string> ids;
    for (const UavConfig& u : s_.uavs)
      if (tel_.count(u.id)) ids.push_back(u.id);
    return ids;
  }
  Rgb ColorOf(const std::string& id) const {
    for (std::size_t i = 0; i < s_.uavs.size(); ++i)
      if (s_.uavs[i].id == id) return VehicleColor(i);
    return {0, 0, 0};
  }
  // The marks on a time axis (vertical lines) or on the map (at their places).
  std::vector<PlotMark> TimeMarks() const {
    std::vector<PlotMark> out;
    for (const Marked& m : marked_) out.push_back({m.t, NAN, MarkName(m.mark), MarkColor(m.mark)});
    return out;
  }
  std::vector<PlotMark> MapMarks() const {
    std::vector<PlotMark> out;
    for (const Marked& m : marked_)
      if (std::isfinite(m.p_W.x())) out.push_back({m.p_W.x(), m.p_W.y(), MarkName(m.mark), MarkColor(m.mark)});
    return out;
  }
  PlotSeries Fence() const {
    PlotSeries f{"arena", {}, {}, {0.2, 0.2, 0.2}, false};
    for (const Vec3& p : ArenaOutlineW(s_)) f.x.push_back(p.x()), f.y.push_back(p.y());
    return f;
  }

  void Save(const LinePlot& p, const std::string& name) {
    std::string error;
    const std::string path = dir_ + "/plots/" + name;
    if (!WriteLinePlotPng(p, path, &error)) throw IoError(error);
    written_.push_back(path);
  }
  void Trajectories();
  void Trajectories3d();
  void Timeline();
  void GrabEngagement();
  void PathFitPlot();
  void Pops();
  void Page();
  mu::data PageData() const;
  mu::data SummaryRows(const nlohmann::json& summary) const;
  mu::data ScenarioRows() const;
  std::string ReplayJson() const;

  const std::string dir_;
  const Scenario& s_;
  const ReportInputs& in_;
  const Tracks tel_;
  const std::vector<nlohmann::json> events_;
  const std::map<std::string, double> deaths_;
  const std::vector<Vec3> balloons_W_;
  std::vector<Marked> marked_;
  std::vector<std::string> written_;
};

// Every vehicle's track in its own colour (top view), the target's path, the balloons.
void RunReport::Trajectories() {
  LinePlot top{"Trajectories (top view, W)", "x east [m]", "y north [m]", {Fence()}, 1200, 750, true, true, {}, {}};
  for (const std::string& id : VehicleIds()) {
    PlotSeries p{id, {}, {}, ColorOf(id), false, 1.5};
    for (const TelemetrySample& a : tel_.at(id)) p.x.push_back(a.p_W.x()), p.y.push_back(a.p_W.y());
    top.series.push_back(std::move(p));
  }
  if (tel_.count("target")) {
    PlotSeries t{"target drone", {}, {}, {0.55, 0.55, 0.55}, false};
    for (const TelemetrySample& a : tel_.at("target")) t.x.push_back(a.p_W.x()), t.y.push_back(a.p_W.y());
    top.series.push_back(std::move(t));
  }
  PlotSeries b{"balloons", {}, {}, ClassColor(DetectionClass::kBalloon), true};
  for (const Vec3& p : balloons_W_) b.x.push_back(p.x()), b.y.push_back(p.y());
  top.series.push_back(std::move(b));
  top.marks = MapMarks();
  Save(top, "trajectories_top.png");
}

// The same in 3D, with real axes.
void RunReport::Trajectories3d() {
  Plot3d p;
  p.title = "Trajectories (3D, W)";
  PlotSeries3 box{"arena", {}, {}, {}, {0.2, 0.2, 0.2}, false};
  for (const Vec3& q : ArenaOutlineW(s_)) box.x.push_back(q.x()), box.y.push_back(q.y()), box.z.push_back(0);
  p.series.push_back(std::move(box));
  for (const std::string& id : VehicleIds()) {
    PlotSeries3 v{id, {}, {}, {}, ColorOf(id), false};
    for (const TelemetrySample& a : tel_.at(id))
      v.x.push_back(a.p_W.x()), v.y.push_back(a.p_W.y()), v.z.push_back(a.p_W.z());
    p.series.push_back(std::move(v));
  }
  if (tel_.count("target")) {
    PlotSeries3 t{"target drone", {}, {}, {}, {0.55, 0.55, 0.55}, false};
    for (const TelemetrySample& a : tel_.at("target"))
      t.x.push_back(a.p_W.x()), t.y.push_back(a.p_W.y()), t.z.push_back(a.p_W.z());
    p.series.push_back(std::move(t));
  }
  PlotSeries3 b{"balloons", {}, {}, {}, ClassColor(DetectionClass::kBalloon), true};
  for (const Vec3& q : balloons_W_) b.x.push_back(q.x()), b.y.push_back(q.y()), b.z.push_back(q.z());
  p.series.push_back(std::move(b));
  for (const Marked& m : marked_)
    if (std::isfinite(m.p_W.x()))
      p.marks.push_back({m.p_W.x(), m.p_W.y(), m.p_W.z(), MarkName(m.mark), MarkColor(m.mark)});
  std::string error;
  const std::string path = dir_ + "/plots/trajectories_3d.png";
  if (!WritePlot3dPng(p, path, &error)) throw IoError(error);
  written_.push_back(path);
}

// The task timeline: a named row per vehicle, a bar per stretch of one task, ending where the
// vehicle died.
void RunReport::Timeline() {
  LinePlot tl{"Tasks of each vehicle",
              "time [s]",
              "",
              {},
              1300,
              std::max(480, 150 + 60 * static_cast<int>(s_.uavs.size())),
              false,
              true,
              {},
              {}};
  std::set<std::string> labelled;
  const std::vector<std::string> ids = VehicleIds();
  for (std::size_t row = 0; row < ids.size(); ++row) {
    const std::string& id = ids[row];
    tl.y_names.push_back(id);
    const auto dead = deaths_.find(id);
    const double end = dead == deaths_.end() ? 1e300 : dead->second;
    const auto& v = tel_.at(id);
    for (std::size_t i = 0; i < v.size() && v[i].t <= end;) {
      std::size_t j = i;
      while (j < v.size() && v[j].task == v[i].task && v[j].t <= end) ++j;
      const double t1 = j < v.size() ? std::min(v[j].t, end) : v.back().t;
      const TaskKind k = ParseTaskKind(v[i].task).value_or(TaskKind::kIdle);
      const double y = static_cast<double>(row + 1);
      PlotSeries bar{labelled.insert(v[i].task).second ? v[i].task : "",
                     {v[i].t, t1, t1, v[i].t},
                     {y - kTimelineBar, y - kTimelineBar, y + kTimelineBar, y + kTimelineBar},
                     TaskColor(k),
                     false,
                     1.0,
                     true};
      tl.series.push_back(std::move(bar));
      i = j;
    }
  }
  tl.marks = TimeMarks();
  Save(tl, "timeline.png");
}

// The grab engagement of the capturing grabber (or the one that tried longest).
void RunReport::GrabEngagement() {
  std::string grabber;
  for (const auto& e : events_)
    if (e.value("kind", "") == "ball_in_basket") grabber = e.value("uav", "");
  if (grabber.empty())
    for (const auto& [id, v] : tel_)
      for (const TelemetrySample& a : v)
        if (a.task == "grab") grabber = id;
  if (grabber.empty() || !tel_.count("ball") || !tel_.count(grabber)) return;
  LinePlot dist{"Grab engagement of " + grabber + ": line-of-sight distance to the ball",
                "time [s]",
                "distance [m]",
                {},
                1100,
                500,
                false,
                true,
                {},
                {}};
  LinePlot yaw{"Grab engagement of " + grabber + ": yaw offset from the line of sight",
               "time [s]",
               "yaw offset [deg]",
               {},
               1100,
               500,
               false,
               true,
               {},
               {}};
  PlotSeries d{"line-of-sight distance", {}, {}, ColorOf(grabber), false, 1.5},
      y{"yaw offset", {}, {}, ColorOf(grabber), false, 1.5};
  const auto& ball = tel_.at("ball");
  for (const TelemetrySample& a : tel_.at(grabber)) {
    if (a.task != "grab" && a.task != "track") continue;
    const TelemetrySample* b = SampleAt(ball, a.t - 1e-6);
    if (!b) break;
    const Vec3 los = b->p_W - a.p_W;
    d.x.push_back(a.t), d.y.push_back(los.norm());
    y.x.push_back(a.t), y.y.push_back(RadToDeg(WrapAngle(std::atan2(los.y(), los.x()) - a.yaw)));
  }
  dist.series.push_back(d), yaw.series.push_back(y);
  dist.marks = yaw.marks = TimeMarks();
  Save(dist, "grab_los_distance.png");
  Save(yaw, "grab_yaw_offset.png");
}

// The path fits against the truth.
void RunReport::PathFitPlot() {
  if (in_.fits.empty()) return;
  LinePlot pf{"Target path: the fitted figure-eight against the truth (top view, W)",
              "x east [m]",
              "y north [m]",
              {},
              1200,
              700,
              true,
              true,
              {},
              {}};
  if (tel_.count("ball")) {
    PlotSeries truth{"ball (truth)", {}, {}, {0.55, 0.55, 0.55}, false};
    for (const TelemetrySample& a : tel_.at("ball")) truth.x.push_back(a.p_W.x()), truth.y.push_back(a.p_W.y());
    pf.series.push_back(truth);
  }
  for (const FittedPath& f : in_.fits) {
    const Rgb c = ColorOf(f.uav);
    PlotSeries m{f.uav + " measured", {}, {}, {0.5 + c.r / 2, 0.5 + c.g / 2, 0.5 + c.b / 2}, true};
    PlotSeries fit{f.uav + " fit, rms " + Fixed(f.rms, 2) + " m", {}, {}, c, false, 2.0};
    for (const Vec3& p : f.measured_W) m.x.push_back(p.x()), m.y.push_back(p.y());
    for (const Vec3& p : f.points_W) fit.x.push_back(p.x()), fit.y.push_back(p.y());
    pf.series.push_back(m), pf.series.push_back(fit);
  }
  Save(pf, "path_fit.png");
}

// Balloons and pops on the map: each popper's track while popping, in its colour.
void RunReport::Pops() {
  LinePlot pops{
      "Balloons and pops (top view, W)", "x east [m]", "y north [m]", {Fence()}, 1200, 650, true, true, {}, {}};
  for (const std::string& id : VehicleIds()) {
    PlotSeries p{id + " popping", {}, {}, ColorOf(id), false, 1.5};
    for (const TelemetrySample& a : tel_.at(id))
      if (a.task == "pop" || a.task == "explore_pop") p.x.push_back(a.p_W.x()), p.y.push_back(a.p_W.y());
    if (!p.x.empty()) pops.series.push_back(std::move(p));
  }
  const std::vector<std::optional<double>> burst = BurstTimes(events_, balloons_W_.size());
  PlotSeries standing{"balloon standing", {}, {}, ClassColor(DetectionClass::kBalloon), true},
      gone{"balloon popped", {}, {}, {0.6, 0.6, 0.6}, true};
  for (std::size_t i = 0; i < balloons_W_.size(); ++i) {
    PlotSeries& into = burst[i] ? gone : standing;
    into.x.push_back(balloons_W_[i].x()), into.y.push_back(balloons_W_[i].y());
  }
  pops.series.push_back(standing), pops.series.push_back(gone);
  for (const PlotMark& m : MapMarks())
    if (m.label == MarkName(EventMark::kPop)) pops.marks.push_back(m);
  Save(pops, "pops.png");
}

mu::data RunReport::SummaryRows(const nlohmann::json& summary) const {
  mu::data rows{mu::data::type::list};
  const auto row = [&](const std::string& k, const std::string& v) { rows << mu::object{{"key", k}, {"value", v}}; };
  for (const auto& [what, how] : OutcomeRows(summary, s_.uavs.size())) row(what, how);
  const nlohmann::json pops = summary["balloons"].value("pop_times_s", nlohmann::json::array());
  if (!pops.empty()) {
    std::string times;
    for (const auto& t : pops) times += (times.empty() ? "" : ", ") + Fixed(t.get<double>(), 1);
    row("pops at [s]", times);
  }
  row("task switches", std::to_string(summary.value("task_switches", 0)));
  row("perception, guidance", summary.value("perception", "") + ", " + summary.value("guidance", ""));
  row("time", Fixed(summary.value("sim_time_s", 0.0), 1) + " s simulated in " +
                  Fixed(summary.value("wall_time_s", 0.0), 1) + " s (" +
                  Factor(summary.value("real_time_factor", 0.0)) + " real time); " +
                  Fixed(summary.value("cpu_time_s", 0.0), 1) + " s of CPU (" +
                  Factor(summary.value("real_time_factor_cpu", 0.0)) + " per core)");
  if (summary.contains("camera"))
    row("cameras", std::to_string(summary["camera"].value("frames", 0)) + " frames, " +
                       Fixed(summary["camera"].value("render_ms_per_frame", 0.0), 1) + " ms each to render");
  return rows;
}

mu::data RunReport::ScenarioRows() const {
  mu::data rows{mu::data::type::list};
  const auto row = [&](const std::string& k, const std::string& v) { rows << mu::object{{"key", k}, {"value", v}}; };
  const Vec3& a = s_.arena.size;
  row("arena", Fixed(a.x(), 0) + " x " + Fixed(a.y(), 0) + " x " + Fixed(a.z(), 0) + " m, A x at " +
                   Fixed(RadToDeg(s_.arena.yaw_from_north), 0) + " deg from north");
  const FigureEightParams& f = s_.target.path;
  row("target path", std::string(ToString(f.shape)) + ", " + Fixed(f.length, 1) + " m by " + Fixed(f.width, 1) +
                         " m, centre " + Fixed(f.center.z(), 1) + " m up");
  std::string speeds;
  for (const SpeedSegment& g : s_.target.speed_schedule)
    speeds += (speeds.empty() ? "" : ", ") + Fixed(g.speed, 1) + " m/s until " + Fixed(g.until, 0) + " s";
  row("target speed", speeds);
  row("balloons", std::to_string(s_.balloons.count) + ", " + Fixed(s_.balloons.diameter, 2) + " m on " +
                      Fixed(s_.balloons.pole_height, 1) + " m poles");
  const Vec3& w = s_.wind.mean;
  row("wind", Fixed(w.norm(), 1) + " m/s mean, gusts " + Fixed(s_.wind.gust, 1) + " m/s");
  row("duration", Fixed(s_.duration, 0) + " s");
  return rows;
}

std::string RunReport::ReplayJson() const {
  const std::vector<CameraStill>& stills = in_.stills;
  std::string json = ReplayData({s_, tel_, events_, in_.fits, stills}).dump();
  // Inside <script>, "</" would end the element: JSON lets the slash be escaped.
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3))
    json.insert(at + 1, "\\");
  return json;
}

mu::data RunReport::PageData() const {
  nlohmann::json summary = nlohmann::json::object();
  if (std::ifstream in(dir_ + "/summary.json"); in) summary = nlohmann::json::parse(in, nullptr, false);
  if (!summary.is_object()) summary = nlohmann::json::object();
  mu::data d;
  d.set("scenario", s_.name);
  d.set("seed", std::to_string(s_.seed));
  d.set("version", VersionString());
  d.set("command_line", CommandLine().empty() ? std::string("(not recorded)") : CommandLine());
  const bool complete = summary.value("mission_complete", false);
  d.set("complete", complete);
  d.set("verdict", complete ? "Mission complete" : "Mission incomplete");
  mu::data why{mu::data::type::list};
  const std::vector<std::string> why_lines = WhyIncomplete(summary);
  for (const std::string& w : why_lines) why << mu::data(w);
  d.set("has_why", !why_lines.empty());
  d.set("why", why);
  d.set("summary", summary.empty() ? mu::data{mu::data::type::list} : SummaryRows(summary));
  d.set("scenario_rows", ScenarioRows());
  mu::data uavs{mu::data::type::list};
  for (std::size_t i = 0; i < s_.uavs.size(); ++i)
    uavs << mu::object{{"id", s_.uavs[i].id},
                       {"role", ToString(s_.uavs[i].role)},
                       {"start", Fixed(s_.uavs[i].start.x(), 1) + ", " + Fixed(s_.uavs[i].start.y(), 1)},
                       {"color", Hex(VehicleColor(i))}};
  d.set("uavs", uavs);
  mu::data faults{mu::data::type::list};
  for (const FaultConfig& f : s_.faults)
    faults << mu::object{{"kind", ToString(f.kind)},
                         {"uav", f.uav.empty() ? std::string("every vehicle") : f.uav},
                         {"at", Fixed(f.at, 1)},
                         {"until", f.until ? Fixed(*f.until, 1) : std::string("the end")}};
  d.set("has_faults", !s_.faults.empty());
  d.set("faults", faults);
  // The replay.
  mu::data replay;
  replay.set("three_js", Base64(embedded::kThreeJs));
  replay.set("orbit_controls_js", Base64(embedded::kOrbitControlsJs));
  replay.set("replay_js", std::string(embedded::kReplayJs));
  replay.set("replay_json", ReplayJson());
  mu::data tasks{mu::data::type::list};
  for (int k = 0; k <= static_cast<int>(kLastTaskKind); ++k)
    tasks << mu::object{{"name", ToString(static_cast<TaskKind>(k))},
                        {"color", Hex(TaskColor(static_cast<TaskKind>(k)))}};
  replay.set("tasks", tasks);
  mu::data marks{mu::data::type::list};
  for (EventMark m : {EventMark::kCapture, EventMark::kPop, EventMark::kFault, EventMark::kSafety, EventMark::kNone})
    marks << mu::object{{"name", m == EventMark::kNone ? "other event" : MarkName(m)}, {"color", Hex(MarkColor(m))}};
  replay.set("marks", marks);
  d.set("replay", replay);
  d.set("replay_on", true);
  mu::data plots{mu::data::type::list};
  for (const std::string& path : written_)
    plots << mu::object{{"title", std::filesystem::path(path).stem().string()}, {"png", Base64(ReadFileOrEmpty(path))}};
  d.set("plots", plots);
  mu::data events{mu::data::type::list};
  for (const auto& e : events_) {
    const double t = e.value("t", 0.0);
    std::string detail = EventText(e), kind = e.value("kind", "");
    detail = detail.size() > kind.size() ? detail.substr(kind.size() + 1) : "";
    events << mu::object{
        {"t", Fixed(t, 3)}, {"t_text", Fixed(t, 2)}, {"uav", e.value("uav", "")}, {"kind", kind}, {"detail", detail}};
  }
  d.set("event_count", std::to_string(events_.size()));
  d.set("events", events);
  return d;
}

void RunReport::Page() { WritePage(dir_ + "/report.html", embedded::kReportTemplate, PageData(), "report"); }

}  // namespace

std::vector<std::string> WriteRunReport(const std::string& dir, const Scenario& s, const ReportInputs& in) {
  return RunReport(dir, s, in).Write();
}

}  // namespace interceptor
