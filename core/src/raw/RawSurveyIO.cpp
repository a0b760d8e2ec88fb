#include "loopscope/core/raw/RawSurveyIO.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/JsonUtil.hpp"
#include "loopscope/core/base/AtomicFile.hpp"

namespace loopscope::core::raw {
namespace fs = std::filesystem;
using json_util::json;

Eigen::Vector3d LaserSpec::beamDirection(int i) const {
  const double fan = fanAngleDeg * M_PI / 180.0;
  const double a = pointsPerLine > 1 ? -0.5 * fan + fan * i / (pointsPerLine - 1) : 0.0;
  return {0.0, std::sin(a), std::cos(a)};
}

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

namespace {

Status writeText(const std::string& path, const std::string& text) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  return writeFileAtomically(path, text);
}

Result<json> readJson(const std::string& path) {
  auto text = readWholeFile(path);
  if (!text) return text.status();
  if (Status st = json_util::checkJsonDepth(*text, path); !st) return st;
  json j = json::parse(*text, nullptr, false);
  if (j.is_discarded()) return makeError(ErrorCode::InvalidInput, path + ": not valid JSON");
  return j;
}

Status badField(const std::string& path, const std::string& what) {
  return makeError(ErrorCode::InvalidInput, path + ": " + what);
}

bool finite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// A loop event id names its submap files (submaps/ID_target.pcd), so it must be a plain file name.
bool safeId(const std::string& id) {
  if (id.empty() || id.size() > 128 || id == "." || id == "..") return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

Status checkCamera(const std::string& path, const CameraSpec& c) {
  const std::string where = "camera '" + c.id + "': ";
  if (c.id.empty()) return badField(path, "a camera has an empty id");
  if (c.width <= 0 || c.height <= 0 || c.width > 65536 || c.height > 65536)
    return badField(path, where + "width and height must be 1..65536 pixels");
  if (!finite({c.fx, c.fy, c.cx, c.cy}) || !(c.fx > 0) || !(c.fy > 0))
    return badField(path, where + "fx and fy must be positive and fx, fy, cx, cy finite (pixels)");
  for (double d : c.distortion) {
    if (!std::isfinite(d)) return badField(path, where + "distortion coefficients must be finite");
  }
  if (!std::isfinite(c.rateHz) || c.rateHz < 0) return badField(path, where + "rate_hz must be finite and >= 0");
  return Status::ok();
}

std::string poseRow(double t, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d p = T.translation();
  const Eigen::Vector3d rpy = rpyFromRotation(T.linear());
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.4f,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f\n", t, p.x(), p.y(), p.z(), rpy[0], rpy[1],
                rpy[2]);
  return buf;
}

json sectionJson(const Section& s) {
  return {{"name", s.name}, {"t_start", s.tStart}, {"t_end", s.tEnd}};
}

}  // namespace

Status writeSurveyMeta(const std::string& dir, const SurveyMeta& m) {
  json cams = json::array();
  for (const auto& c : m.cameras) {
    cams.push_back({{"id", c.id},
                    {"width", c.width},
                    {"height", c.height},
                    {"fx", c.fx},
                    {"fy", c.fy},
                    {"cx", c.cx},
                    {"cy", c.cy},
                    {"distortion_k1_k2_p1_p2_k3", c.distortion},
                    {"rate_hz", c.rateHz}});
  }
  json sections = json::array();
  for (const auto& s : m.sections) sections.push_back(sectionJson(s));
  const auto& L = m.laser;
  json j = {{"format", "loopscope-raw"},
            {"format_version", m.formatVersion},
            {"generator", m.generator},
            {"preset", m.preset},
            {"seed", m.seed},
            {"frames",
             "world: x east, y north, z up (m); body: x forward, y left, z up; laser: z boresight, "
             "beams in its y-z plane; camera: OpenCV (x right, y down, z optical axis)"},
            {"laser",
             {{"model", L.model},
              {"line_rate_hz", L.lineRateHz},
              {"fan_angle_deg", L.fanAngleDeg},
              {"points_per_line", L.pointsPerLine},
              {"min_range_m", L.minRangeM},
              {"max_range_m", L.maxRangeM},
              {"range_noise_m", L.rangeNoiseM},
              {"range_noise_per_m", L.rangeNoisePerM},
              {"grazing_limit_deg", L.grazingLimitDeg},
              {"grazing_dropout_start_deg", L.grazingDropoutStartDeg},
              {"random_dropout", L.randomDropout}}},
            {"cameras", cams},
            {"T_body_laser", json_util::poseToJson(m.T_body_laser)},
            {"T_body_camera", json_util::poseToJson(m.T_body_camera)},
            {"sections", sections}};
  if (m.navigationAidedSigmaM > 0.0)
    j["navigation"] = {{"aided_sigma_m", m.navigationAidedSigmaM}, {"aided_tau_s", m.navigationAidedTauS}};
  return writeText((fs::path(dir) / RawPaths::kSurvey).string(), j.dump(2) + "\n");
}

Result<SurveyMeta> readSurveyMeta(const std::string& dir) {
  const std::string path = (fs::path(dir) / RawPaths::kSurvey).string();
  auto j = readJson(path);
  if (!j) return j.status();
  try {
    if (j->value("format", "") != "loopscope-raw") return badField(path, "not a loopscope raw survey (format field)");
    SurveyMeta m;
    m.formatVersion = j->at("format_version").get<int>();
    if (m.formatVersion != 1)
      return badField(path, "format_version " + std::to_string(m.formatVersion) + " is not supported (1 is)");
    m.generator = j->value("generator", "");
    m.preset = j->value("preset", "");
    m.seed = j->value("seed", std::uint64_t{0});
    if (j->contains("navigation")) {
      const json& nav = j->at("navigation");
      m.navigationAidedSigmaM = nav.value("aided_sigma_m", 0.0);
      m.navigationAidedTauS = nav.value("aided_tau_s", 0.0);
      if (!std::isfinite(m.navigationAidedSigmaM) || m.navigationAidedSigmaM < 0 ||
          !std::isfinite(m.navigationAidedTauS) || m.navigationAidedTauS < 0)
        return badField(path, "navigation: aided_sigma_m and aided_tau_s must be finite and >= 0");
    }
    const json& L = j->at("laser");
    m.laser.model = L.value("model", m.laser.model);
    m.laser.lineRateHz = L.at("line_rate_hz").get<double>();
    m.laser.fanAngleDeg = L.at("fan_angle_deg").get<double>();
    m.laser.pointsPerLine = L.at("points_per_line").get<int>();
    m.laser.minRangeM = L.at("min_range_m").get<double>();
    m.laser.maxRangeM = L.at("max_range_m").get<double>();
    for (const json& c : j->at("cameras")) {
      CameraSpec cam;
      cam.id = c.at("id").get<std::string>();
      cam.width = c.at("width").get<int>();
      cam.height = c.at("height").get<int>();
      cam.fx = c.at("fx").get<double>();
      cam.fy = c.at("fy").get<double>();
      cam.cx = c.at("cx").get<double>();
      cam.cy = c.at("cy").get<double>();
      cam.distortion = c.at("distortion_k1_k2_p1_p2_k3").get<std::array<double, 5>>();
      cam.rateHz = c.value("rate_hz", 0.0);
      if (Status st = checkCamera(path, cam); !st) return st;
      for (const auto& other : m.cameras) {
        if (other.id == cam.id) return badField(path, "two cameras have the id '" + cam.id + "'");
      }
      m.cameras.push_back(cam);
    }
    std::string why;
    auto Tl = json_util::poseFromJson(j->at("T_body_laser"), why);
    if (!Tl) return badField(path, "T_body_laser: " + why);
    m.T_body_laser = *Tl;
    auto Tc = json_util::poseFromJson(j->at("T_body_camera"), why);
    if (!Tc) return badField(path, "T_body_camera: " + why);
    m.T_body_camera = *Tc;
    for (const json& s : j->at("sections")) {
      m.sections.push_back(
          {s.at("name").get<std::string>(), s.at("t_start").get<double>(), s.at("t_end").get<double>()});
    }
    const LaserSpec& ls = m.laser;
    if (ls.pointsPerLine <= 0 || ls.pointsPerLine > 1000000 || !(ls.lineRateHz > 0) || !std::isfinite(ls.lineRateHz))
      return badField(path, "laser: points_per_line must be 1..1000000 and line_rate_hz positive and finite");
    if (!(ls.fanAngleDeg > 0 && ls.fanAngleDeg < 360) || !(ls.minRangeM >= 0) || !(ls.maxRangeM > ls.minRangeM) ||
        !std::isfinite(ls.maxRangeM))
      return badField(path, "laser: fan_angle_deg must be in (0, 360) and 0 <= min_range_m < max_range_m (finite)");
    for (const auto& sec : m.sections) {
      if (!finite({sec.tStart, sec.tEnd}) || sec.tEnd < sec.tStart)
        return badField(path, "section '" + sec.name + "': t_start and t_end must be finite with t_start <= t_end");
    }
    return m;
  } catch (const json::exception& e) {
    return badField(path, std::string("missing or wrong field (") + e.what() + ")");
  }
}

Status writeNavigation(const std::string& path, const std::vector<NavSample>& nav) {
  std::string text = "t,x,y,z,roll,pitch,yaw\n";
  text.reserve(nav.size() * 80);
  for (const auto& s : nav) text += poseRow(s.t, s.T_world_body);
  return writeText(path, text);
}

Result<std::vector<NavSample>> readNavigation(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(ErrorCode::NotFound, path + ": navigation log not found");
  std::string line;
  std::getline(in, line);
  if (line.rfind("t,x,y,z,roll,pitch,yaw", 0) != 0) return badField(path, "header must be t,x,y,z,roll,pitch,yaw");
  std::vector<NavSample> out;
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    double v[7];
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]) !=
        7) {
      return badField(path, "line " + std::to_string(lineNo) + " does not have 7 numbers");
    }
    for (double x : v) {
      if (!std::isfinite(x)) return badField(path, "line " + std::to_string(lineNo) + " has a non-finite value");
    }
    if (!out.empty() && v[0] <= out.back().t)
      return badField(path, "line " + std::to_string(lineNo) + ": times must increase");
    NavSample s;
    s.t = v[0];
    s.T_world_body.linear() = rotationFromRpy(v[4], v[5], v[6]);
    s.T_world_body.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    out.push_back(s);
  }
  if (out.empty()) return badField(path, "navigation log has no samples");
  return out;
}

Status writeFrames(const std::string& path, const std::vector<CameraFrame>& frames) {
  std::string text = "t,camera,file\n";
  char buf[64];
  for (const auto& f : frames) {
    std::snprintf(buf, sizeof(buf), "%.4f,", f.t);
    text += buf + f.cameraId + "," + f.file + "\n";
  }
  return writeText(path, text);
}

Result<std::vector<CameraFrame>> readFrames(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(ErrorCode::NotFound, path + ": camera frame list not found");
  std::string line;
  std::getline(in, line);
  std::vector<CameraFrame> out;
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string t, cam, file;
    if (!std::getline(ss, t, ',') || !std::getline(ss, cam, ',') || !std::getline(ss, file)) {
      return badField(path, "line " + std::to_string(lineNo) + " must be t,camera,file");
    }
    std::size_t used = 0;
    double time = NAN;
    try {
      time = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != t.size() || !std::isfinite(time))
      return badField(path, "line " + std::to_string(lineNo) + ": bad time '" + t + "'");
    if (cam.empty() || file.empty())
      return badField(path, "line " + std::to_string(lineNo) + ": camera and file must not be empty");
    out.push_back({time, cam, file});
  }
  return out;
}

Status writeEvents(const std::string& path, const std::vector<LoopEvent>& events) {
  json arr = json::array();
  for (const auto& e : events) {
    json o = {{"id", e.id}, {"section", e.section}, {"t_target", e.tTarget}, {"t_source", e.tSource}};
    if (e.referenceCategory) o["reference_category"] = toString(*e.referenceCategory);
    arr.push_back(o);
  }
  return writeText(path, json({{"loop_events", arr}}).dump(2) + "\n");
}

Result<std::vector<LoopEvent>> readEvents(const std::string& path) {
  auto j = readJson(path);
  if (!j) return j.status();
  std::vector<LoopEvent> out;
  try {
    for (const json& e : j->at("loop_events")) {
      LoopEvent ev;
      ev.id = e.at("id").get<std::string>();
      ev.section = e.value("section", "");
      ev.tTarget = e.at("t_target").get<double>();
      ev.tSource = e.at("t_source").get<double>();
      if (e.contains("reference_category"))
        ev.referenceCategory = sceneCategoryFromString(e["reference_category"].get<std::string>());
      if (!safeId(ev.id))
        return badField(path, "loop event id '" + ev.id +
                                  "' must be 1-128 letters, digits, '_', '-' or '.' (it names the submap files)");
      if (!finite({ev.tTarget, ev.tSource})) return badField(path, "loop event '" + ev.id + "': times must be finite");
      for (const auto& other : out) {
        if (other.id == ev.id)
          return badField(path, "two loop events have the id '" + ev.id +
                                    "'; each needs its own (the second would overwrite the first's submaps)");
      }
      out.push_back(ev);
    }
  } catch (const json::exception& e) {
    return badField(path, std::string("missing or wrong field (") + e.what() + ")");
  }
  return out;
}

Status writeTruth(const std::string& dir, const SurveyTruth& truth) {
  json loops = json::array();
  for (const auto& l : truth.loops) {
    loops.push_back({{"id", l.id},
                     {"T_world_body_target", json_util::poseToJson(l.T_world_body_target)},
                     {"T_world_body_source", json_util::poseToJson(l.T_world_body_source)},
                     {"T_target_source", json_util::poseToJson(l.T_target_source)}});
  }
  json j = {{"T_body_laser_true", json_util::poseToJson(truth.T_body_laser)},
            {"T_body_camera_true", json_util::poseToJson(truth.T_body_camera)},
            {"loops", loops}};
  json extra = json::parse(truth.extraJson, nullptr, false);
  if (extra.is_object()) {
    for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  }
  Status s = writeText((fs::path(dir) / RawPaths::kTruth).string(), j.dump(2) + "\n");
  if (!s) return s;
  return writeNavigation((fs::path(dir) / RawPaths::kTruthTrajectory).string(), truth.trajectory);
}

Result<SurveyTruth> readTruth(const std::string& dir) {
  const std::string path = (fs::path(dir) / RawPaths::kTruth).string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return makeError(ErrorCode::NotFound, path + ": no ground truth (real surveys have none)");
  auto j = readJson(path);
  if (!j) return j.status();
  SurveyTruth t;
  std::string why;
  try {
    auto Tl = json_util::poseFromJson(j->at("T_body_laser_true"), why);
    auto Tc = json_util::poseFromJson(j->at("T_body_camera_true"), why);
    if (!Tl || !Tc) return badField(path, "extrinsics: " + why);
    t.T_body_laser = *Tl;
    t.T_body_camera = *Tc;
    for (const json& l : j->at("loops")) {
      LoopTruth lt;
      lt.id = l.at("id").get<std::string>();
      auto a = json_util::poseFromJson(l.at("T_world_body_target"), why);
      auto b = json_util::poseFromJson(l.at("T_world_body_source"), why);
      auto c = json_util::poseFromJson(l.at("T_target_source"), why);
      if (!a || !b || !c) return badField(path, "loop " + lt.id + ": " + why);
      lt.T_world_body_target = *a;
      lt.T_world_body_source = *b;
      lt.T_target_source = *c;
      t.loops.push_back(lt);
    }
  } catch (const json::exception& e) {
    return badField(path, std::string("missing or wrong field (") + e.what() + ")");
  }
  auto traj = readNavigation((fs::path(dir) / RawPaths::kTruthTrajectory).string());
  if (!traj) return traj.status();
  t.trajectory = std::move(traj).value();
  return t;
}

}  // namespace loopscope::core::raw
