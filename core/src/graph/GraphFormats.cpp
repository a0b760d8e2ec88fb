#include "loopscope/core/graph/GraphFormats.hpp"

#include <iomanip>
#include <map>
#include <sstream>

#include "base/JsonUtil.hpp"

namespace loopscope::core {
namespace {

/// [t; q.xyz] = P [phi; rho], first order.
Matrix6d gToOurs() {
  Matrix6d P = Matrix6d::Zero();
  P.topRightCorner<3, 3>().setIdentity();
  P.bottomLeftCorner<3, 3>() = 0.5 * Eigen::Matrix3d::Identity();
  return P;
}

void writePose(std::ostream& os, const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::Vector3d t = T.translation();
  os << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
}

bool readPose(std::istringstream& in, Eigen::Isometry3d& T) {
  double v[7];
  for (double& x : v)
    if (!(in >> x)) return false;
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 0.5 && q.norm() < 1.5)) return false;
  q.normalize();
  T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T.matrix().allFinite();
}

Status lineError(const std::string& origin, int line, const std::string& what) {
  return makeError(ErrorCode::InvalidInput, origin + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

std::string writeG2o(const PoseGraph& g) {
  std::ostringstream os;
  os << std::setprecision(17);
  os << "# loopscope pose graph: " << g.vertices.size() << " submaps, " << g.edges.size() << " edges\n";
  bool anyPrior = false;
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    const GraphVertex& v = g.vertices[i];
    os << "# LOOPSCOPE_VERTEX " << i << ' ' << v.id << ' ' << v.timestamp << '\n';
    os << "VERTEX_SE3:QUAT " << i << ' ';
    writePose(os, v.T_world);
    os << '\n';
    if (v.positionPrior) {
      anyPrior = true;
      const Eigen::Matrix3d& C = v.positionPriorCovariance;
      os << "# LOOPSCOPE_PRIOR " << i << ' ' << v.positionPrior->x() << ' ' << v.positionPrior->y() << ' '
         << v.positionPrior->z() << ' ' << C(0, 0) << ' ' << C(0, 1) << ' ' << C(0, 2) << ' ' << C(1, 1) << ' '
         << C(1, 2) << ' ' << C(2, 2) << '\n';
    }
  }
  if (!anyPrior && !g.vertices.empty()) os << "FIX 0\n";
  const Matrix6d P = gToOurs();
  const Matrix6d Pinv = P.inverse();
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    const GraphEdge& e = g.edges[k];
    os << "# LOOPSCOPE_EDGE " << k << ' ' << toString(e.kind) << ' ' << e.label << '\n';
    os << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ';
    writePose(os, e.T_from_to);
    const Matrix6d I = Pinv.transpose() * e.information * Pinv;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) os << ' ' << I(r, c);
    os << '\n';
  }
  return os.str();
}

Result<PoseGraph> parseG2o(const std::string& text, const std::string& origin) {
  PoseGraph g;
  std::map<long, std::size_t> index;  // g2o id -> vertex
  std::map<std::size_t, std::pair<std::string, double>> names;
  std::map<std::size_t, std::pair<EdgeKind, std::string>> edgeNames;
  std::map<std::size_t, std::pair<Eigen::Vector3d, Eigen::Matrix3d>> priors;
  std::istringstream all(text);
  std::string line;
  int lineNo = 0;
  const Matrix6d P = gToOurs();
  while (std::getline(all, line)) {
    ++lineNo;
    std::istringstream in(line);
    std::string tag;
    if (!(in >> tag)) continue;
    if (tag == "#") {
      std::string kind;
      in >> kind;
      if (kind == "LOOPSCOPE_VERTEX") {
        std::size_t i;
        std::string id;
        double t;
        if (in >> i >> id >> t) names[i] = {id, t};
      } else if (kind == "LOOPSCOPE_EDGE") {
        std::size_t k;
        std::string ek, label;
        if (in >> k >> ek >> label)
          edgeNames[k] = {ek == "loop-closure" ? EdgeKind::LoopClosure : EdgeKind::Odometry, label};
      } else if (kind == "LOOPSCOPE_PRIOR") {
        std::size_t i;
        double v[9];
        in >> i;
        bool ok = bool(in);
        for (double& x : v) ok = ok && bool(in >> x);
        if (!ok) return lineError(origin, lineNo, "LOOPSCOPE_PRIOR needs an index and 9 numbers");
        Eigen::Matrix3d C;
        C << v[3], v[4], v[5], v[4], v[6], v[7], v[5], v[7], v[8];
        priors[i] = {Eigen::Vector3d(v[0], v[1], v[2]), C};
      }
      continue;
    }
    if (tag[0] == '#') continue;
    if (tag == "VERTEX_SE3:QUAT") {
      long id;
      GraphVertex v;
      if (!(in >> id) || !readPose(in, v.T_world))
        return lineError(origin, lineNo, "VERTEX_SE3:QUAT needs id x y z qx qy qz qw");
      if (index.count(id)) return lineError(origin, lineNo, "vertex " + std::to_string(id) + " is defined twice");
      index[id] = g.vertices.size();
      v.id = std::to_string(id);
      g.vertices.push_back(v);
    } else if (tag == "EDGE_SE3:QUAT") {
      long a, b;
      GraphEdge e;
      if (!(in >> a >> b) || !readPose(in, e.T_from_to))
        return lineError(origin, lineNo, "EDGE_SE3:QUAT needs id1 id2 x y z qx qy qz qw and 21 information entries");
      if (!index.count(a) || !index.count(b)) return lineError(origin, lineNo, "edge refers to an undefined vertex");
      Matrix6d I;
      for (int r = 0; r < 6; ++r)
        for (int c = r; c < 6; ++c) {
          if (!(in >> I(r, c))) return lineError(origin, lineNo, "EDGE_SE3:QUAT needs 21 information entries");
          I(c, r) = I(r, c);
        }
      if (!I.allFinite()) return lineError(origin, lineNo, "the information matrix is not finite");
      e.from = index[a];
      e.to = index[b];
      e.information = P.transpose() * I * P;
      e.label = "odometry";
      g.edges.push_back(e);
    } else if (tag == "FIX") {
      continue;  // the optimiser fixes the gauge itself
    } else {
      return lineError(origin, lineNo,
                       "'" + tag + "' is not a record loopscope reads (VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX)");
    }
  }
  for (const auto& [i, n] : names)
    if (i < g.vertices.size()) g.vertices[i].id = n.first, g.vertices[i].timestamp = n.second;
  for (const auto& [k, n] : edgeNames)
    if (k < g.edges.size()) g.edges[k].kind = n.first, g.edges[k].label = n.second;
  for (const auto& [i, p] : priors)
    if (i < g.vertices.size()) g.vertices[i].positionPrior = p.first, g.vertices[i].positionPriorCovariance = p.second;
  return g;
}

std::string graphToJson(const PoseGraph& g) {
  using json_util::json;
  json vertices = json::array(), edges = json::array();
  for (const auto& v : g.vertices) {
    json o = {{"id", v.id}, {"timestamp", v.timestamp}, {"T_world", json_util::poseToJson(v.T_world)}};
    if (v.T_world_true) o["T_world_true"] = json_util::poseToJson(*v.T_world_true);
    if (v.positionPrior) {
      o["position_prior"] = {
          {"position", {v.positionPrior->x(), v.positionPrior->y(), v.positionPrior->z()}},
          {"covariance",
           {{v.positionPriorCovariance(0, 0), v.positionPriorCovariance(0, 1), v.positionPriorCovariance(0, 2)},
            {v.positionPriorCovariance(1, 0), v.positionPriorCovariance(1, 1), v.positionPriorCovariance(1, 2)},
            {v.positionPriorCovariance(2, 0), v.positionPriorCovariance(2, 1), v.positionPriorCovariance(2, 2)}}}};
    }
    vertices.push_back(o);
  }
  for (const auto& e : g.edges) {
    json info = json::array();
    for (int r = 0; r < 6; ++r) {
      json row = json::array();
      for (int c = 0; c < 6; ++c) row.push_back(e.information(r, c));
      info.push_back(row);
    }
    edges.push_back({{"kind", toString(e.kind)},
                     {"from", g.vertices[e.from].id},
                     {"to", g.vertices[e.to].id},
                     {"label", e.label},
                     {"T_from_to", json_util::poseToJson(e.T_from_to)},
                     {"information", info}});
  }
  json j = {{"format", "loopscope-pose-graph"},
            {"version", 1},
            {"convention", "T_from_to maps 'to' points into 'from'; information of a right perturbation [phi; rho]"},
            {"vertices", vertices},
            {"edges", edges}};
  return j.dump(2) + "\n";
}

}  // namespace loopscope::core
