#include "core/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "core/units.h"

namespace interceptor {

// ----- small pieces of the scenario model ----------------------------------------------------

bool TakeoffZone::Contains(const Vec2& p, double margin) const {
  return std::abs(p.x() - center.x()) <= size.x() / 2 - margin && std::abs(p.y() - center.y()) <= size.y() / 2 - margin;
}

Pose ArenaConfig::X_WA() const {
  // A x points at heading yaw_from_north (clockwise from north); its ENU yaw is pi/2 - heading.
  return {RotZ(YawNedToEnu(yaw_from_north)), Vec3::Zero()};
}

bool ArenaConfig::Contains(const Vec3& p, double margin) const {
  return std::abs(p.x()) <= size.x() / 2 - margin && std::abs(p.y()) <= size.y() / 2 - margin && p.z() >= margin &&
         p.z() <= size.z() - margin;
}

double TargetConfig::SpeedAt(double t) const {
  for (const SpeedSegment& seg : speed_schedule)
    if (t < seg.until) return seg.speed;
  return speed_schedule.empty() ? 0.0 : speed_schedule.back().speed;
}

const char* ToString(UavRole role) { return role == UavRole::kGrabber ? "grabber" : "popper"; }

const char* ToString(FaultKind kind) {
  switch (kind) {
    case FaultKind::kDead: return "dead";
    case FaultKind::kCommLoss: return "comm_loss";
    case FaultKind::kCameraBlackout: return "camera_blackout";
    case FaultKind::kVehicleLinkLoss: return "vehicle_link_loss";
  }
  return "?";
}

const UavConfig* Scenario::FindUav(const std::string& id) const {
  for (const UavConfig& u : uavs)
    if (u.id == id) return &u;
  return nullptr;
}

// ----- the reader: typed access with positions, collected errors -----------------------------

namespace {

constexpr size_t kMaxInputBytes = 1 << 20;  // a scenario is a few kB; refuse megabytes of YAML
constexpr double kMaxDistance = 10000;      // [m] bound on any length in a scenario
constexpr double kMaxDuration = 24 * 3600;  // [s]
constexpr double kMaxSpeed = 50;            // [m/s] target and wind speeds
constexpr int kMaxBalloons = 50;
constexpr std::size_t kMaxUavs = 16;
constexpr size_t kMaxFaults = 200;
constexpr size_t kMaxSpeedSegments = 100;
constexpr size_t kMaxStringChars = 128;           // a name or an id: it titles reports and names files
constexpr double kUavFootprint = 1.2;             // [m] the challenge's size limit on the ground
constexpr double kRandomBalloonSeparation = 4.0;  // [m] between randomly placed balloons
constexpr double kRandomBalloonWallMargin = 3.0;  // [m] from the net
constexpr int kRandomPlacementTries = 10000;

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

struct Location {
  int line = 0;  // 1-based; 0 when unknown
  int column = 0;
};

Location LocationOf(const YAML::Node& node) {
  if (!node.IsDefined()) return {};
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

class Reader {
 public:
  // `text`: the YAML itself, for what only the characters tell (QuoteLeftOpen).
  explicit Reader(std::string source, std::string_view text = {}) : source_(std::move(source)), text_(text) {}

  // A scalar at `loc` that opens a quote and does not close it on its line. yaml-cpp lets a quote
  // left open run on to the end of the file, taking in every line after it (a scenario's strings
  // are one line each; tests/core/scenario_test.cc, "unterminated quote").
  bool QuoteLeftOpen(Location loc) const {
    if (loc.line < 1 || loc.column < 1) return false;
    std::size_t at = 0;
    for (int line = 1; line < loc.line; ++line) {
      at = text_.find('\n', at);
      if (at == std::string_view::npos) return false;
      ++at;
    }
    at += static_cast<std::size_t>(loc.column - 1);
    if (at >= text_.size() || (text_[at] != '"' && text_[at] != '\'')) return false;
    const char quote = text_[at];
    for (std::size_t i = at + 1; i < text_.size() && text_[i] != '\n'; ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;  // an escaped character
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' is a single quote inside single quotes
        } else {
          return false;
        }
      }
    }
    return true;
  }

  // At most kMaxErrors are kept (a file that repeats one mistake thousands of times, through
  // aliases, reports the first and how many more; tests/core/scenario_test.cc).
  static constexpr std::size_t kMaxErrors = 50;
  void Error(Location loc, const std::string& path, const std::string& what) {
    if (errors_.size() >= kMaxErrors) {
      ++more_;
      return;
    }
    errors_.push_back(Line(loc, path, what));
  }
  // An error after which nothing else the file says can be trusted: the only one reported.
  [[noreturn]] void Fatal(Location loc, const std::string& path, const std::string& what) {
    throw InputError(Line(loc, path, what));
  }
  void Error(const std::string& path, const std::string& what) { Error(Location{}, path, what); }

  void Remember(const std::string& path, Location loc) {
    if (loc.line > 0) locations_[path] = loc;
  }
  // The location of a path, or of its nearest ancestor that was seen.
  Location LocationFor(std::string path) const {
    while (true) {
      auto it = locations_.find(path);
      if (it != locations_.end()) return it->second;
      const size_t cut = path.find_last_of(".[");
      if (cut == std::string::npos) break;
      path = path.substr(0, cut);
    }
    return {1, 1};
  }

  const std::vector<std::string>& errors() const { return errors_; }
  // All the errors as one message, the ones not kept counted at its end.
  std::string Message() const {
    std::string msg;
    for (const auto& e : errors_) msg += (msg.empty() ? "" : "\n") + e;
    if (more_ > 0) msg += "\n... and " + std::to_string(more_) + " more errors";
    return msg;
  }

 private:
  std::string Line(Location loc, const std::string& path, const std::string& what) const {
    if (loc.line == 0) loc = LocationFor(path);
    std::ostringstream os;
    os << source_ << ":" << std::max(loc.line, 1) << ":" << std::max(loc.column, 1) << ": "
       << (path.empty() ? "(top-level)" : path) << ": " << what;
    return os.str();
  }
  std::string source_;
  std::string_view text_;
  std::vector<std::string> errors_;
  std::size_t more_ = 0;
  std::map<std::string, Location> locations_;
};

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string Index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

// One YAML mapping being read: every key asked for is "known"; Finish() reports the others.
class MapReader {
 public:
  MapReader(Reader& r, const YAML::Node& node, std::string path) : r_(r), node_(node), path_(std::move(path)) {
    r_.Remember(path_, LocationOf(node_));
    valid_ = node_.IsMap();
    if (!node_.IsDefined() || node_.IsNull()) {
      valid_ = false;
      null_ = true;
    } else if (!valid_) {
      r_.Error(LocationOf(node_), path_, "expected a mapping of keys to values");
    }
    if (valid_) {
      std::set<std::string> seen;
      for (auto it = node_.begin(); it != node_.end(); ++it) {
        if (!it->first.IsScalar()) {
          r_.Error(LocationOf(it->first), path_, "keys must be plain names");
          continue;
        }
        const std::string key = it->first.Scalar();
        if (!seen.insert(key).second) r_.Error(LocationOf(it->first), Join(path_, key), "duplicate key");
        r_.Remember(Join(path_, key), LocationOf(it->second));
        key_locations_[key] = LocationOf(it->first);
      }
    }
  }

  bool valid() const { return valid_; }
  bool absent() const { return null_; }
  const std::string& path() const { return path_; }

  // The child node for key (undefined if absent); marks the key known.
  YAML::Node Child(const std::string& key, bool required) {
    known_.push_back(key);
    if (!valid_) {
      // An absent optional section takes its defaults; its required keys are not asked for.
      return YAML::Node(YAML::NodeType::Undefined);
    }
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
    if (required) r_.Error(LocationOf(node_), path_, "missing required key '" + key + "'");
    return YAML::Node(YAML::NodeType::Undefined);
  }

  bool Number(const std::string& key, double& out, double lo, double hi, bool required = false) {
    const YAML::Node n = Child(key, required);
    if (!n.IsDefined()) return false;
    return ReadNumber(n, Join(path_, key), out, lo, hi);
  }
  bool Angle(const std::string& key, double& out_rad, double lo_deg, double hi_deg, bool required = false) {
    double deg = RadToDeg(out_rad);
    if (!Number(key, deg, lo_deg, hi_deg, required)) return false;
    out_rad = DegToRad(deg);
    return true;
  }
  bool Integer(const std::string& key, long long& out, long long lo, long long hi, bool required = false) {
    const YAML::Node n = Child(key, required);
    if (!n.IsDefined()) return false;
    const std::string p = Join(path_, key);
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
      r_.Error(LocationOf(n), p, "expected a whole number");
      return false;
    }
    if (v < lo || v > hi) {
      r_.Error(
          LocationOf(n), p,
          "value " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return false;
    }
    out = v;
    return true;
  }
  bool Bool(const std::string& key, bool& out, bool required = false) {
    const YAML::Node n = Child(key, required);
    if (!n.IsDefined()) return false;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      r_.Error(LocationOf(n), Join(path_, key), "expected true or false");
      return false;
    }
    out = v;
    return true;
  }
  bool String(const std::string& key, std::string& out, bool required = false) {
    const YAML::Node n = Child(key, required);
    if (!n.IsDefined()) return false;
    if (!n.IsScalar() || n.Scalar().empty()) {
      r_.Error(LocationOf(n), Join(path_, key), "expected a non-empty string");
      return false;
    }
    if (r_.QuoteLeftOpen(LocationOf(n)))  // the rest of the file is inside the string
      r_.Fatal(LocationOf(n), Join(path_, key), "a quote left open: its string runs on to the end of the file");
    if (n.Scalar().size() > kMaxStringChars) {
      r_.Error(LocationOf(n), Join(path_, key),
               "at most " + std::to_string(kMaxStringChars) + " characters (this has " +
                   std::to_string(n.Scalar().size()) + ")");
      return false;
    }
    out = n.Scalar();
    return true;
  }
  bool Choice(const std::string& key, std::string& out, const std::vector<std::string>& choices,
              bool required = false) {
    std::string v;
    if (!String(key, v, required)) return false;
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      r_.Error(LocationOf(Child(key, false)), Join(path_, key), "'" + v + "' is not one of: " + list);
      return false;
    }
    out = v;
    return true;
  }
  // A fixed-size list of numbers, e.g. size_m: [100, 60, 20].
  template <int N>
  bool Vector(const std::string& key, Eigen::Matrix<double, N, 1>& out, double lo, double hi, bool required = false) {
    const YAML::Node n = Child(key, required);
    if (!n.IsDefined()) return false;
    return ReadVector<N>(r_, n, Join(path_, key), out, lo, hi);
  }

  template <int N>
  static bool ReadVector(Reader& r, const YAML::Node& n, const std::string& p, Eigen::Matrix<double, N, 1>& out,
                         double lo, double hi) {
    if (!n.IsSequence() || n.size() != static_cast<size_t>(N)) {
      r.Error(LocationOf(n), p, "expected a list of " + std::to_string(N) + " numbers");
      return false;
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i)
      if (!ReadNumber(r, n[static_cast<size_t>(i)], Index(p, static_cast<size_t>(i)), v[i], lo, hi)) return false;
    out = v;
    return true;
  }

  static bool ReadNumber(Reader& r, const YAML::Node& n, const std::string& p, double& out, double lo, double hi) {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
      r.Error(LocationOf(n), p, "expected a number");
      return false;
    }
    if (!std::isfinite(v)) {
      r.Error(LocationOf(n), p, "must be a finite number");
      return false;
    }
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "value " << v << " is out of range [" << lo << ", " << hi << "]";
      r.Error(LocationOf(n), p, os.str());
      return false;
    }
    out = v;
    return true;
  }
  bool ReadNumber(const YAML::Node& n, const std::string& p, double& out, double lo, double hi) {
    return ReadNumber(r_, n, p, out, lo, hi);
  }

  // A nested mapping; absent means "all defaults".
  MapReader Sub(const std::string& key, bool required = false) {
    return MapReader(r_, Child(key, required), Join(path_, key));
  }

  // A list of at most `max_items` maps, each given to f; a longer one is refused unread, so that
  // no count of aliased items costs more than its error (tests/app/hostile/).
  template <typename F>
  void List(const std::string& key, bool required, std::size_t max_items, F f) {
    const YAML::Node n = Child(key, required);
    if (!n.IsDefined() || n.IsNull()) return;
    const std::string p = Join(path_, key);
    if (!n.IsSequence()) {
      r_.Error(LocationOf(n), p, "expected a list");
      return;
    }
    if (n.size() > max_items) {
      r_.Error(LocationOf(n), p,
               "at most " + std::to_string(max_items) + " items (this list has " + std::to_string(n.size()) + ")");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      MapReader item(r_, n[i], Index(p, i));
      if (item.valid()) {
        f(item, i);
        item.Finish();
      } else if (item.absent()) {
        r_.Error(LocationOf(n), Index(p, i), "empty list item");
      }
    }
  }

  // Reports every key that was never asked for, with the nearest known key as a suggestion.
  void Finish() {
    if (!valid_) return;
    for (const auto& [key, loc] : key_locations_) {
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string best;
      size_t best_d = std::string::npos;
      for (const auto& k : known_) {
        const size_t d = EditDistance(key, k);
        if (d < best_d) {
          best_d = d;
          best = k;
        }
      }
      std::string msg = "unknown key '" + key + "'";
      if (!best.empty() && best_d <= std::max<size_t>(2, key.size() / 3)) msg += "; did you mean '" + best + "'?";
      r_.Error(loc, Join(path_, key), msg);
    }
  }

 private:
  Reader& r_;
  YAML::Node node_;
  std::string path_;
  bool valid_ = false;
  bool null_ = false;
  std::vector<std::string> known_;
  std::map<std::string, Location> key_locations_;
};

// ----- reading each section ------------------------------------------------------------------

void ReadArena(MapReader m, ArenaConfig& a) {
  m.Vector<3>("size_m", a.size, 1, kMaxDistance);
  m.Angle("yaw_from_north_deg", a.yaw_from_north, -360, 360);
  MapReader tz = m.Sub("takeoff_zone");
  tz.Vector<2>("center_m", a.takeoff_zone.center, -kMaxDistance, kMaxDistance);
  tz.Vector<2>("size_m", a.takeoff_zone.size, 1, kMaxDistance);
  tz.Finish();
  m.Finish();
}

void ReadTarget(Reader& r, MapReader m, TargetConfig& t) {
  MapReader p = m.Sub("path");
  std::string shape = ToString(t.path.shape);
  if (p.Choice("shape", shape, {"lemniscate", "racetrack"})) ParsePathShape(shape, t.path.shape);
  p.Vector<3>("center_m", t.path.center, -kMaxDistance, kMaxDistance);
  p.Number("length_m", t.path.length, 1, kMaxDistance);
  p.Number("width_m", t.path.width, 0.5, kMaxDistance);
  p.Angle("yaw_deg", t.path.orientation.yaw, -360, 360);
  p.Angle("pitch_deg", t.path.orientation.pitch, -90, 90);
  p.Angle("roll_deg", t.path.orientation.roll, -90, 90);
  p.Finish();

  if (m.Child("speed_schedule", false).IsDefined()) {
    std::vector<SpeedSegment> schedule;
    m.List("speed_schedule", false, kMaxSpeedSegments, [&](MapReader& s, size_t) {
      SpeedSegment seg;
      s.Number("until_s", seg.until, 0, kMaxDuration, true);
      s.Number("speed_mps", seg.speed, 0.1, kMaxSpeed, true);
      schedule.push_back(seg);
    });
    if (schedule.empty()) r.Error(Join(m.path(), "speed_schedule"), "needs at least one segment");
    for (size_t i = 1; i < schedule.size(); ++i)
      if (!(schedule[i].until > schedule[i - 1].until))
        r.Error(Index(Join(m.path(), "speed_schedule"), i) + ".until_s", "times must increase along the schedule");
    if (!schedule.empty()) t.speed_schedule = schedule;
  }

  MapReader b = m.Sub("ball");
  b.Number("diameter_m", t.ball.diameter, 0.01, 1);
  b.Number("mass_kg", t.ball.mass, 0.001, 2);
  b.Number("tether_m", t.ball.tether, 0.1, 10);
  b.Number("release_force_n", t.ball.release_force, 0.1, 200);
  b.Finish();
  m.Finish();
}

void ReadBalloons(Reader& r, MapReader m, BalloonsConfig& b) {
  long long count = b.count;
  const bool has_count = m.Integer("count", count, 0, kMaxBalloons);
  b.count = static_cast<int>(count);
  m.Number("diameter_m", b.diameter, 0.05, 5);
  m.Number("pole_height_m", b.pole_height, 0, 100);
  m.Bool("random", b.random);
  const YAML::Node pos = m.Child("positions_m", false);
  const std::string ppath = Join(m.path(), "positions_m");
  if (pos.IsDefined() && !pos.IsNull()) {
    if (b.random) {
      r.Error(LocationOf(pos), ppath, "give either positions_m or random: true, not both");
    } else if (!pos.IsSequence()) {
      r.Error(LocationOf(pos), ppath, "expected a list of [x, y] positions");
    } else if (pos.size() > static_cast<size_t>(kMaxBalloons)) {  // before any pairwise check
      r.Error(LocationOf(pos), ppath,
              std::to_string(pos.size()) + " positions: at most " + std::to_string(kMaxBalloons) + " balloons");
    } else {
      b.positions.clear();
      for (size_t i = 0; i < pos.size(); ++i) {
        Vec2 v;
        if (MapReader::ReadVector<2>(r, pos[i], Index(ppath, i), v, -kMaxDistance, kMaxDistance))
          b.positions.push_back(v);
        r.Remember(Index(ppath, i), LocationOf(pos[i]));
      }
      if (!has_count) b.count = static_cast<int>(pos.size());
      if (static_cast<size_t>(b.count) != pos.size())
        r.Error(LocationOf(pos), ppath,
                "lists " + std::to_string(pos.size()) + " positions but count is " + std::to_string(b.count));
    }
  } else if (m.valid() && !b.random && has_count && b.count > 0 && static_cast<size_t>(b.count) != b.positions.size()) {
    r.Error(Join(m.path(), "count"), "needs positions_m with that many positions, or random: true");
  }
  m.Finish();
}

// ----- the randomize block ---------------------------------------------------------------------

bool IsKeep(const YAML::Node& n) { return n.IsScalar() && n.Scalar() == "keep"; }

// [lo, hi] with lo <= hi, both in [min, max].
bool ReadRange(Reader& r, const YAML::Node& n, const std::string& p, RandomRange& out, double min, double max) {
  Vec2 v;
  if (!MapReader::ReadVector<2>(r, n, p, v, min, max)) return false;
  if (v.x() > v.y()) {
    r.Error(LocationOf(n), p, "the range's low end is above its high end");
    return false;
  }
  out = {v.x(), v.y()};
  return true;
}

// A range under `key` of a mapping, if it is there; false only for one that is wrong.
bool OptionalRange(Reader& r, MapReader& m, const std::string& key, RandomRange& out, double min, double max) {
  const YAML::Node n = m.Child(key, false);
  return !n.IsDefined() || ReadRange(r, n, Join(m.path(), key), out, min, max);
}

// {min: [...], max: [...]}, each component's min at most its max.
bool ReadBox(Reader& r, MapReader m, RandomBox<3>& out, double min, double max) {
  RandomBox<3> b;
  // Both ends read (and their problems reported) before either is judged.
  const bool lo_ok = m.Vector<3>("min", b.lo, min, max, true);
  const bool ok = m.Vector<3>("max", b.hi, min, max, true) && lo_ok;
  m.Finish();
  if (!ok) return false;
  if ((b.lo.array() > b.hi.array()).any()) {
    r.Error(m.path(), "min is above max in some component");
    return false;
  }
  out = b;
  return true;
}

// A quantity of the block: `keep` empties it; otherwise `read` parses the node into it.
template <class T, class F>
void ReadDraw(MapReader& m, const std::string& key, std::optional<T>& out, F read) {
  const YAML::Node n = m.Child(key, false);
  if (!n.IsDefined()) return;
  if (IsKeep(n)) {
    out.reset();
    return;
  }
  T v = out.value_or(T{});
  if (read(n, Join(m.path(), key), v)) out = v;
}

void ReadPathDraws(Reader& r, MapReader& m, RandomizeConfig& c) {
  const YAML::Node whole = m.Child("target.path", false);
  if (whole.IsDefined()) {
    if (!IsKeep(whole)) r.Error(LocationOf(whole), Join(m.path(), "target.path"), "expected keep");
    c.shapes.reset(), c.length.reset(), c.width.reset(), c.center.reset(), c.orientation_deg.reset();
  }
  ReadDraw(m, "target.path.shape", c.shapes, [&](const YAML::Node& n, const std::string& p, auto& v) {
    v.clear();
    const auto one = [&](const YAML::Node& e, const std::string& ep) {
      PathShape s;
      if (e.IsScalar() && ParsePathShape(e.Scalar(), s)) return v.push_back(s), true;
      r.Error(LocationOf(e), ep, "expected lemniscate or racetrack");
      return false;
    };
    if (n.IsScalar()) return one(n, p);
    if (!n.IsSequence() || n.size() == 0) {
      r.Error(LocationOf(n), p, "expected keep, a shape or a list of shapes to choose from");
      return false;
    }
    bool ok = true;
    for (size_t i = 0; i < n.size(); ++i) ok = one(n[i], Index(p, i)) && ok;
    return ok;
  });
  ReadDraw(m, "target.path.length_m", c.length,
           [&](const YAML::Node& n, const std::string& p, auto& v) { return ReadRange(r, n, p, v, 1, kMaxDistance); });
  ReadDraw(m, "target.path.width_m", c.width, [&](const YAML::Node& n, const std::string& p, auto& v) {
    return ReadRange(r, n, p, v, 0.5, kMaxDistance);
  });
  ReadDraw(m, "target.path.center_m", c.center, [&](const YAML::Node& n, const std::string& p, auto& v) {
    return ReadBox(r, MapReader(r, n, p), v, -kMaxDistance, kMaxDistance);
  });
  ReadDraw(
      m, "target.path.orientation_deg", c.orientation_deg,
      [&](const YAML::Node& n, const std::string& p, auto& v) { return ReadBox(r, MapReader(r, n, p), v, -90, 90); });
}

void ReadRandomize(Reader& r, MapReader m, RandomizeConfig& c) {
  if (!m.valid()) return;
  ReadPathDraws(r, m, c);
  ReadDraw(m, "target.speed_schedule", c.speed_schedule, [&](const YAML::Node& n, const std::string& p, auto& v) {
    MapReader s(r, n, p);
    if (!s.valid()) return false;
    const bool slow_ok = OptionalRange(r, s, "slow_mps", v.slow, 0.1, kMaxSpeed);
    const bool ok = OptionalRange(r, s, "fast_mps", v.fast, 0.1, kMaxSpeed) && slow_ok;
    s.Number("switch_s", v.switch_s, 0, kMaxDuration);
    s.Finish();
    return ok;
  });
  if (const YAML::Node n = m.Child("balloons", false); n.IsDefined()) {
    if (IsKeep(n) || (n.IsScalar() && n.Scalar() == "random"))
      c.balloons_random = !IsKeep(n);
    else
      r.Error(LocationOf(n), Join(m.path(), "balloons"), "expected keep or random");
  }
  ReadDraw(m, "wind", c.wind, [&](const YAML::Node& n, const std::string& p, auto& v) {
    MapReader w(r, n, p);
    if (!w.valid()) return false;
    const bool speed_ok = OptionalRange(r, w, "speed_mps", v.speed, 0, kMaxSpeed);
    const bool ok = OptionalRange(r, w, "gust_mps", v.gust, 0, kMaxSpeed) && speed_ok;
    w.Finish();
    return ok;
  });
  ReadDraw(m, "uavs.start_jitter_m", c.start_jitter, [&](const YAML::Node& n, const std::string& p, auto& v) {
    return MapReader::ReadNumber(r, n, p, v, 0, kMaxDistance);
  });
  m.Finish();
}

void ReadWind(MapReader m, WindConfig& w) {
  m.Vector<3>("mean_mps", w.mean, -kMaxSpeed, kMaxSpeed);
  m.Number("gust_mps", w.gust, 0, kMaxSpeed);
  m.Finish();
}

void ReadCamera(MapReader m, CameraConfig& c) {
  long long w = c.width, h = c.height;
  if (m.Integer("width_px", w, 16, kMaxCameraPx)) c.width = static_cast<int>(w);
  if (m.Integer("height_px", h, 16, kMaxCameraPx)) c.height = static_cast<int>(h);
  m.Angle("hfov_deg", c.hfov, 5, 170);
  m.Number("rate_hz", c.rate, 0.1, 240);
  m.Angle("tilt_deg", c.tilt_down, -90, 90);
  m.Finish();
}

void ReadStress(MapReader m, StressConfig& c) {
  m.Number("noise_sigma", c.noise_sigma, 0, 64);
  m.Bool("motion_blur", c.motion_blur);
  double exposure_ms = c.exposure * 1000;
  if (m.Number("exposure_ms", exposure_ms, 0.1, 100)) c.exposure = exposure_ms / 1000;
  m.Bool("glare", c.glare);
  long long n = c.distractors;
  if (m.Integer("distractors", n, 0, 200)) c.distractors = static_cast<int>(n);
  m.Finish();
}

void ReadCameras(MapReader m, CamerasConfig& c) {
  ReadCamera(m.Sub("hand"), c.hand);
  ReadCamera(m.Sub("gimbal"), c.gimbal);
  ReadCamera(m.Sub("down"), c.down);
  ReadStress(m.Sub("stress"), c.stress);
  m.Finish();
}

void ReadVehicle(MapReader m, VehicleConfig& v) {
  m.Number("mass_kg", v.mass, 0.1, 100);
  m.Number("max_speed_mps", v.max_speed, 0.5, 50);
  m.Number("max_climb_mps", v.max_climb, 0.1, 20);
  m.Number("max_descent_mps", v.max_descent, 0.1, 20);
  m.Angle("max_tilt_deg", v.max_tilt, 5, 60);
  m.Angle("max_yaw_rate_deg", v.max_yaw_rate, 5, 720);
  m.Number("velocity_rise_s", v.velocity_rise, 0.2, 10);
  m.Number("arm_reach_m", v.arm_reach, 0.1, 2);
  m.Number("gripper_radius_m", v.gripper_radius, 0.08, 0.6);
  m.Number("arm_height_m", v.arm_height, -0.5, 0.5);
  m.Number("command_timeout_s", v.command_timeout, 0.05, 10);
  m.Finish();
}

bool IsIdentifier(const std::string& id) {
  if (id.empty() || id.size() > 32 || !std::isalpha(static_cast<unsigned char>(id[0]))) return false;
  return std::all_of(id.begin(), id.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

void ReadUavs(Reader& r, MapReader& top, std::vector<UavConfig>& uavs) {
  uavs.clear();
  top.List("uavs", true, kMaxUavs, [&](MapReader& u, size_t) {
    UavConfig c;
    if (u.String("id", c.id, true) && !IsIdentifier(c.id))
      r.Error(Join(u.path(), "id"),
              "a UAV id is a letter, then up to 31 letters, digits or _ (it names files, "
              "columns, topics and model bodies)");
    std::string role;
    if (u.Choice("role", role, {"grabber", "popper"}, true))
      c.role = role == "grabber" ? UavRole::kGrabber : UavRole::kPopper;
    u.Vector<2>("start_m", c.start, -kMaxDistance, kMaxDistance, true);
    uavs.push_back(c);
  });
}

void ReadFaults(MapReader& top, std::vector<FaultConfig>& faults) {
  faults.clear();
  top.List("faults", false, kMaxFaults, [&](MapReader& f, size_t) {
    FaultConfig c;
    f.Number("at_s", c.at, 0, kMaxDuration, true);
    double until = 0;
    if (f.Number("until_s", until, 0, kMaxDuration)) c.until = until;
    f.String("uav", c.uav);
    std::string kind;
    if (f.Choice("kind", kind, {"dead", "comm_loss", "camera_blackout", "vehicle_link_loss"}, true))
      c.kind = kind == "dead"              ? FaultKind::kDead
               : kind == "comm_loss"       ? FaultKind::kCommLoss
               : kind == "camera_blackout" ? FaultKind::kCameraBlackout
                                           : FaultKind::kVehicleLinkLoss;
    faults.push_back(c);
  });
}

// ----- consistency and geometry --------------------------------------------------------------

Vec3 BalloonTopCentre(const BalloonsConfig& b, const Vec2& p) {
  return Vec3(p.x(), p.y(), b.pole_height + b.diameter / 2);
}

void DrawRandomBalloons(Scenario& s) {
  Rng rng = Rng(s.seed).Fork("balloons");
  s.balloons.positions.clear();
  const double hx = s.arena.size.x() / 2 - kRandomBalloonWallMargin;
  const double hy = s.arena.size.y() / 2 - kRandomBalloonWallMargin;
  for (int tries = 0; tries < kRandomPlacementTries && static_cast<int>(s.balloons.positions.size()) < s.balloons.count;
       ++tries) {
    // Drawn to the centimetre, so that `config show` prints positions that reload exactly.
    const Vec2 p(std::round(rng.Uniform(-hx, hx) * 100) / 100, std::round(rng.Uniform(-hy, hy) * 100) / 100);
    if (s.arena.takeoff_zone.Contains(p, -(s.balloons.diameter / 2 + kRandomBalloonWallMargin))) continue;
    bool clear = true;
    for (const Vec2& q : s.balloons.positions) clear = clear && (p - q).norm() >= kRandomBalloonSeparation;
    if (clear) s.balloons.positions.push_back(p);
  }
}

// The path, and the ball hanging below it, inside the arena.
void CheckPath(Reader& r, const Scenario& s) {
  const std::string why = FigureEightInvalidReason(s.target.path);
  if (!why.empty()) {
    r.Error("target.path", why);
    return;
  }
  const FigureEightPath path(s.target.path, 512);
  const double hang = s.target.ball.tether + s.target.ball.diameter;
  for (const Vec3& p : path.points()) {
    if (s.arena.Contains(p) && p.z() - hang > 0) continue;
    std::ostringstream os;
    os.precision(3);
    os << "the target path leaves the arena (at [" << p.x() << ", " << p.y() << ", " << p.z() << "] m, with the ball "
       << hang << " m below it)";
    r.Error("target.path", os.str());
    return;
  }
}

// Balloons: inside, out of the take-off zone, apart from each other (drawn first when random).
void CheckBalloons(Reader& r, Scenario& s) {
  const ArenaConfig& a = s.arena;
  const BalloonsConfig& b = s.balloons;
  if (b.pole_height + b.diameter > a.size.z())
    r.Error("balloons.pole_height_m", "balloons on these poles would reach above the arena");
  if (b.random) {
    DrawRandomBalloons(s);
    if (static_cast<int>(b.positions.size()) < b.count)
      r.Error("balloons.count", "cannot place " + std::to_string(b.count) + " balloons at random in this arena");
  }
  for (size_t i = 0; i < b.positions.size(); ++i) {
    const std::string p = Index("balloons.positions_m", i);
    const Vec2& q = b.positions[i];
    if (!a.Contains(BalloonTopCentre(b, q), 0) || std::abs(q.x()) > a.size.x() / 2 - b.diameter / 2 ||
        std::abs(q.y()) > a.size.y() / 2 - b.diameter / 2)
      r.Error(p, "the balloon does not fit inside the arena");
    if (a.takeoff_zone.Contains(q, -b.diameter / 2)) r.Error(p, "the balloon is inside the take-off zone");
    for (size_t j = 0; j < i; ++j)
      if ((q - b.positions[j]).norm() < b.diameter)
        r.Error(p, "the balloon overlaps balloon " + std::to_string(j) + " (closer than its diameter)");
  }
}

// UAVs: unique ids, inside the take-off zone, not on top of each other.
void CheckUavs(Reader& r, const Scenario& s) {
  if (s.uavs.empty()) r.Error("uavs", "at least one UAV is needed");
  if (s.uavs.size() > kMaxUavs) r.Error("uavs", "at most " + std::to_string(kMaxUavs) + " UAVs");
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const UavConfig& u = s.uavs[i];
    if (u.id.empty()) continue;
    for (size_t j = 0; j < i; ++j)
      if (s.uavs[j].id == u.id) r.Error(Index("uavs", i) + ".id", "duplicate UAV id '" + u.id + "'");
    if (!s.arena.takeoff_zone.Contains(u.start, kUavFootprint / 2))
      r.Error(Index("uavs", i) + ".start_m", "the UAV must start inside the take-off zone");
    for (size_t j = 0; j < i; ++j)
      if ((u.start - s.uavs[j].start).norm() < kUavFootprint * std::numbers::sqrt2)
        r.Error(Index("uavs", i) + ".start_m", "starts too close to " + s.uavs[j].id);
  }
}

void CheckFaults(Reader& r, const Scenario& s) {
  for (size_t i = 0; i < s.faults.size(); ++i) {
    const FaultConfig& f = s.faults[i];
    const std::string p = Index("faults", i);
    if (!f.uav.empty() && !s.FindUav(f.uav)) r.Error(p + ".uav", "no UAV with id '" + f.uav + "'");
    if (f.uav.empty() && f.kind != FaultKind::kCommLoss) r.Error(p + ".uav", "this fault needs a uav");
    if (f.until && *f.until <= f.at) r.Error(p + ".until_s", "must be after at_s");
    if (f.at > s.duration) r.Error(p + ".at_s", "is after the end of the mission (duration_s)");
  }
}

void CheckGeometry(Reader& r, Scenario& s) {
  const ArenaConfig& a = s.arena;
  // Take-off zone inside the arena.
  const Vec2 tz_half = a.takeoff_zone.size / 2;
  if (std::abs(a.takeoff_zone.center.x()) + tz_half.x() > a.size.x() / 2 ||
      std::abs(a.takeoff_zone.center.y()) + tz_half.y() > a.size.y() / 2)
    r.Error("arena.takeoff_zone", "the take-off zone does not fit inside the arena");
  CheckPath(r, s);
  CheckBalloons(r, s);
  CheckUavs(r, s);
  CheckFaults(r, s);
}

}  // namespace

namespace {
// The line (from 1) where a second YAML document starts, or 0: a `---` line after content, or
// content after a `...` line. (yaml-cpp's LoadAll would tell too, but loops for ever on some
// inputs, e.g. a lone ",": fuzz/scenario_fuzz.cc.)
int SecondDocumentLine(const std::string& yaml) {
  bool content = false, ended = false;
  int n = 0;
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) {
    ++n;
    const auto marker = [&](const char* m) {
      return line.rfind(m, 0) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    };
    const std::size_t first = line.find_first_not_of(" \t\r");
    const bool blank = first == std::string::npos || line[first] == '#';
    if (marker("---")) {
      if (content || ended) return n;
      const std::size_t rest = line.find_first_not_of(" \t\r", 3);
      content = rest != std::string::npos && line[rest] != '#';
      continue;
    }
    if (marker("...")) {
      ended = content;
      continue;
    }
    if (blank || line[0] == '%') continue;  // comments, directives
    if (ended) return n;
    content = true;
  }
  return 0;
}
}  // namespace

Scenario LoadScenarioFromString(const std::string& yaml, const std::string& source_name) {
  Reader r(source_name, yaml);
  Scenario s;
  if (yaml.size() > kMaxInputBytes) throw InputError(source_name + ":1:1: (top level): file is larger than 1 MiB");
  YAML::Node root;
  try {
    if (const int line = SecondDocumentLine(yaml); line > 0)
      throw InputError(source_name + ":" + std::to_string(line) +
                       ":1: (top level): a second YAML document; a scenario is one (no second '---')");
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source_name << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": (yaml): syntax error: " << e.msg;
    throw InputError(os.str());
  }
  MapReader top(r, root, "");
  if (!top.valid()) {
    if (top.absent()) r.Error("", "the scenario is empty");
    throw InputError(r.errors().front());
  }
  top.String("name", s.name);
  long long seed = static_cast<long long>(s.seed);
  if (top.Integer("seed", seed, 0, (1LL << 53))) s.seed = static_cast<std::uint64_t>(seed);
  top.Number("duration_s", s.duration, 1, kMaxDuration);
  ReadArena(top.Sub("arena"), s.arena);
  ReadTarget(r, top.Sub("target"), s.target);
  ReadBalloons(r, top.Sub("balloons"), s.balloons);
  ReadWind(top.Sub("wind"), s.wind);
  ReadCameras(top.Sub("cameras"), s.cameras);
  ReadVehicle(top.Sub("vehicle"), s.vehicle);
  ReadUavs(r, top, s.uavs);
  ReadFaults(top, s.faults);
  ReadRandomize(r, top.Sub("randomize"), s.randomize);
  top.Finish();
  if (r.errors().empty()) CheckGeometry(r, s);

  if (!r.errors().empty()) throw InputError(r.Message());
  return s;
}

void ValidateScenario(Scenario& s, const std::string& source_name) {
  Reader r(source_name);
  CheckGeometry(r, s);
  if (!r.errors().empty()) throw InputError(r.Message());
}

// Only a regular file of at most kMaxInputBytes is read: a FIFO would block, a device never end
// (tests/app/cli_test.cmake: config check on a FIFO, /dev/zero, a directory).
Scenario LoadScenarioFromFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw InputError(path + ":1:1: (file): cannot open the file");
  if (std::filesystem::is_directory(st)) throw InputError(path + ":1:1: (file): a directory, not a scenario file");
  if (!std::filesystem::is_regular_file(st))
    throw InputError(path + ":1:1: (file): not a regular file (a FIFO, a socket or a device): refused");
  if (const std::uintmax_t size = std::filesystem::file_size(path, ec); !ec && size > kMaxInputBytes)
    throw InputError(path + ":1:1: (file): " + std::to_string(size) + " bytes: a scenario is at most 1 MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ":1:1: (file): cannot open the file");
  std::ostringstream os;
  os << in.rdbuf();
  return LoadScenarioFromString(os.str(), path);
}

Scenario LoadDefaultScenario() { return LoadScenarioFromString(DefaultScenarioYaml(), "<embedded challenge1.yaml>"); }

// ----- writing back --------------------------------------------------------------------------

namespace {
// yaml-cpp formats doubles with max_digits10 (0.1 -> 0.10000000000000001); 10 significant digits
// round-trip every value a person writes.
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
YAML::Node Flow(YAML::Node n) {
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
template <int N>
YAML::Node VecNode(const Eigen::Matrix<double, N, 1>& v) {
  YAML::Node n;
  for (int i = 0; i < N; ++i) n.push_back(Num(v[i]));
  return Flow(n);
}

// The arena and its take-off zone.
void ArenaToYaml(YAML::Node& root, const Scenario& s) {
  YAML::Node arena;
  arena["size_m"] = VecNode<3>(s.arena.size);
  arena["yaw_from_north_deg"] = Num(RadToDeg(s.arena.yaw_from_north));
  arena["takeoff_zone"]["center_m"] = VecNode<2>(s.arena.takeoff_zone.center);
  arena["takeoff_zone"]["size_m"] = VecNode<2>(s.arena.takeoff_zone.size);
  root["arena"] = arena;
}

// The target: its path, speed schedule and ball.
void TargetToYaml(YAML::Node& root, const Scenario& s) {
  YAML::Node path;
  path["shape"] = ToString(s.target.path.shape);
  path["center_m"] = VecNode<3>(s.target.path.center);
  path["length_m"] = Num(s.target.path.length);
  path["width_m"] = Num(s.target.path.width);
  path["yaw_deg"] = Num(RadToDeg(s.target.path.orientation.yaw));
  path["pitch_deg"] = Num(RadToDeg(s.target.path.orientation.pitch));
  path["roll_deg"] = Num(RadToDeg(s.target.path.orientation.roll));
  root["target"]["path"] = path;
  for (const SpeedSegment& seg : s.target.speed_schedule) {
    YAML::Node n;
    n["until_s"] = Num(seg.until);
    n["speed_mps"] = Num(seg.speed);
    root["target"]["speed_schedule"].push_back(Flow(n));
  }
  YAML::Node ball;
  ball["diameter_m"] = Num(s.target.ball.diameter);
  ball["mass_kg"] = Num(s.target.ball.mass);
  ball["tether_m"] = Num(s.target.ball.tether);
  ball["release_force_n"] = Num(s.target.ball.release_force);
  root["target"]["ball"] = ball;
}

// The balloons, at their resolved positions.
void BalloonsToYaml(YAML::Node& root, const Scenario& s) {
  YAML::Node balloons;
  balloons["count"] = s.balloons.count;
  balloons["diameter_m"] = Num(s.balloons.diameter);
  balloons["pole_height_m"] = Num(s.balloons.pole_height);
  // The resolved positions are written out (also when drawn at random), so the output reloads
  // to the same balloons.
  YAML::Node positions(YAML::NodeType::Sequence);
  for (const Vec2& p : s.balloons.positions) positions.push_back(VecNode<2>(p));
  balloons["positions_m"] = positions;
  root["balloons"] = balloons;
}

// The wind, the vehicles and the faults.
void WindUavsFaultsToYaml(YAML::Node& root, const Scenario& s) {
  root["wind"]["mean_mps"] = VecNode<3>(s.wind.mean);
  root["wind"]["gust_mps"] = Num(s.wind.gust);
  for (const UavConfig& u : s.uavs) {
    YAML::Node n;
    n["id"] = u.id;
    n["role"] = ToString(u.role);
    n["start_m"] = VecNode<2>(u.start);
    root["uavs"].push_back(Flow(n));
  }
  root["faults"] = YAML::Node(YAML::NodeType::Sequence);
  for (const FaultConfig& f : s.faults) {
    YAML::Node n;
    n["at_s"] = Num(f.at);
    if (f.until) n["until_s"] = Num(*f.until);
    if (!f.uav.empty()) n["uav"] = f.uav;
    n["kind"] = ToString(f.kind);
    root["faults"].push_back(Flow(n));
  }
}

// The cameras and their stress settings.
void CamerasToYaml(YAML::Node& root, const Scenario& s) {
  auto camera = [](const CameraConfig& c) {
    YAML::Node n;
    n["width_px"] = c.width;
    n["height_px"] = c.height;
    n["hfov_deg"] = Num(RadToDeg(c.hfov));
    n["rate_hz"] = Num(c.rate);
    n["tilt_deg"] = Num(RadToDeg(c.tilt_down));
    return Flow(n);
  };
  root["cameras"]["hand"] = camera(s.cameras.hand);
  root["cameras"]["gimbal"] = camera(s.cameras.gimbal);
  root["cameras"]["down"] = camera(s.cameras.down);
  {
    YAML::Node n;
    const StressConfig& st = s.cameras.stress;
    n["noise_sigma"] = Num(st.noise_sigma);
    n["motion_blur"] = st.motion_blur;
    n["exposure_ms"] = Num(st.exposure * 1000);
    n["glare"] = st.glare;
    n["distractors"] = st.distractors;
    root["cameras"]["stress"] = Flow(n);
  }
}

// The airframe and its autopilot's limits.
void VehicleToYaml(YAML::Node& root, const Scenario& s) {
  YAML::Node v;
  v["mass_kg"] = Num(s.vehicle.mass);
  v["max_speed_mps"] = Num(s.vehicle.max_speed);
  v["max_climb_mps"] = Num(s.vehicle.max_climb);
  v["max_descent_mps"] = Num(s.vehicle.max_descent);
  v["max_tilt_deg"] = Num(RadToDeg(s.vehicle.max_tilt));
  v["max_yaw_rate_deg"] = Num(RadToDeg(s.vehicle.max_yaw_rate));
  v["velocity_rise_s"] = Num(s.vehicle.velocity_rise);
  v["arm_reach_m"] = Num(s.vehicle.arm_reach);
  v["gripper_radius_m"] = Num(s.vehicle.gripper_radius);
  v["arm_height_m"] = Num(s.vehicle.arm_height);
  v["command_timeout_s"] = Num(s.vehicle.command_timeout);
  root["vehicle"] = v;
}

// The randomize block, every quantity named (keep, or what is drawn).
void RandomizeToYaml(YAML::Node& root, const Scenario& s) {
  const RandomizeConfig& c = s.randomize;
  YAML::Node n;
  const auto range = [](const std::optional<RandomRange>& v) {
    return v ? VecNode<2>(Vec2(v->lo, v->hi)) : YAML::Node("keep");
  };
  const auto box = [](const std::optional<RandomBox<3>>& v) {
    if (!v) return YAML::Node("keep");
    YAML::Node b;
    b["min"] = VecNode<3>(v->lo);
    b["max"] = VecNode<3>(v->hi);
    return Flow(b);
  };
  if (c.shapes) {
    YAML::Node shapes;
    for (PathShape p : *c.shapes) shapes.push_back(ToString(p));
    n["target.path.shape"] = Flow(shapes);
  } else {
    n["target.path.shape"] = "keep";
  }
  n["target.path.length_m"] = range(c.length);
  n["target.path.width_m"] = range(c.width);
  n["target.path.center_m"] = box(c.center);
  n["target.path.orientation_deg"] = box(c.orientation_deg);
  if (c.speed_schedule) {
    YAML::Node sp;
    sp["slow_mps"] = range(c.speed_schedule->slow);
    sp["fast_mps"] = range(c.speed_schedule->fast);
    sp["switch_s"] = Num(c.speed_schedule->switch_s);
    n["target.speed_schedule"] = Flow(sp);
  } else {
    n["target.speed_schedule"] = "keep";
  }
  n["balloons"] = c.balloons_random ? "random" : "keep";
  if (c.wind) {
    YAML::Node w;
    w["speed_mps"] = range(c.wind->speed);
    w["gust_mps"] = range(c.wind->gust);
    n["wind"] = Flow(w);
  } else {
    n["wind"] = "keep";
  }
  n["uavs.start_jitter_m"] = c.start_jitter ? YAML::Node(Num(*c.start_jitter)) : YAML::Node("keep");
  root["randomize"] = n;
}

}  // namespace

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Node root;
  root["name"] = s.name;
  root["seed"] = s.seed;
  root["duration_s"] = Num(s.duration);
  ArenaToYaml(root, s);
  TargetToYaml(root, s);
  BalloonsToYaml(root, s);
  WindUavsFaultsToYaml(root, s);
  CamerasToYaml(root, s);
  VehicleToYaml(root, s);
  RandomizeToYaml(root, s);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace interceptor
