// The only translation unit that includes Ceres.
#include "loopscope/core/graph/PoseGraphOptimiser.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>

#include "loopscope/core/geometry/Kabsch.hpp"
#include "loopscope/core/geometry/Se3.hpp"

namespace loopscope::core {
namespace {

/// Upper-triangular U with U^T U = information (so |U xi|^2 = xi^T I xi).
template <int N>
Eigen::Matrix<double, N, N> sqrtInformation(const Eigen::Matrix<double, N, N>& information) {
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(0.5 * (information + information.transpose()));
  if (llt.info() != Eigen::Success) return Eigen::Matrix<double, N, N>::Identity();
  return llt.matrixU();
}

/// r = U [2 q_e.xyz; t_e] with (q_e, t_e) = T_ij^-1 T_a^-1 T_b: to first order the right
/// perturbation [phi; rho] of PoseGraph.hpp.
class RelativePoseCost {
 public:
  RelativePoseCost(const Eigen::Isometry3d& Z, const Matrix6d& information)
      : qInv_(Eigen::Quaterniond(Z.rotation()).conjugate()), t_(Z.translation()), U_(sqrtInformation<6>(information)) {}

  template <class T>
  bool operator()(const T* qa, const T* ta, const T* qb, const T* tb, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(qa), q_b(qb);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_a(ta), p_b(tb);
    const Eigen::Quaternion<T> q_aInv = q_a.conjugate();
    const Eigen::Quaternion<T> q_ab = q_aInv * q_b;
    const Eigen::Matrix<T, 3, 1> p_ab = q_aInv * (p_b - p_a);
    const Eigen::Quaternion<T> zInv = qInv_.template cast<T>();
    Eigen::Quaternion<T> q_e = zInv * q_ab;
    if (q_e.w() < T(0)) q_e.coeffs() = -q_e.coeffs();
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = T(2.0) * q_e.vec();
    e.template tail<3>() = zInv * (p_ab - t_.template cast<T>());
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = U_.template cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Isometry3d& Z, const Matrix6d& information) {
    return new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 4, 3, 4, 3>(new RelativePoseCost(Z, information));
  }

 private:
  Eigen::Quaterniond qInv_;
  Eigen::Vector3d t_;
  Matrix6d U_;
};

class PositionPriorCost {
 public:
  PositionPriorCost(const Eigen::Vector3d& p, const Eigen::Matrix3d& covariance)
      : p_(p), U_(sqrtInformation<3>(covariance.inverse())) {}
  template <class T>
  bool operator()(const T* t, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pos(t);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = U_.template cast<T>() * (pos - p_.template cast<T>());
    return true;
  }
  static ceres::CostFunction* create(const Eigen::Vector3d& p, const Eigen::Matrix3d& covariance) {
    return new ceres::AutoDiffCostFunction<PositionPriorCost, 3, 3>(new PositionPriorCost(p, covariance));
  }

 private:
  Eigen::Vector3d p_;
  Eigen::Matrix3d U_;
};

class CancelCallback : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const CancelToken& c) : cancel_(c) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return cancel_.cancelled() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  CancelToken cancel_;
};

ceres::LossFunction* makeLoss(RobustLoss l, double scale) {
  switch (l) {
    case RobustLoss::Huber:
      return new ceres::HuberLoss(scale);
    case RobustLoss::Cauchy:
      return new ceres::CauchyLoss(scale);
    case RobustLoss::None:
      break;
  }
  return nullptr;
}

double whitenedNorm(const GraphEdge& e, const Eigen::Isometry3d& Ta, const Eigen::Isometry3d& Tb) {
  const Vector6d xi = logSE3(e.T_from_to.inverse() * Ta.inverse() * Tb);
  return std::sqrt(std::max(0.0, xi.dot(e.information * xi)));
}

}  // namespace

std::string toString(RobustLoss l) {
  return l == RobustLoss::None ? "none" : l == RobustLoss::Huber ? "huber" : "cauchy";
}

std::optional<RobustLoss> robustLossFromString(const std::string& s) {
  if (s == "none") return RobustLoss::None;
  if (s == "huber") return RobustLoss::Huber;
  if (s == "cauchy") return RobustLoss::Cauchy;
  return std::nullopt;
}

Result<OptimiseResult> optimisePoseGraph(const PoseGraph& g, const OptimiseSettings& s, const CancelToken& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  if (g.vertices.empty()) return makeError(ErrorCode::InvalidInput, "the pose graph has no vertices");
  if (!(s.lossScale > 0.0) || !std::isfinite(s.lossScale))
    return makeError(ErrorCode::InvalidInput, "robust loss scale must be a positive number of sigmas");
  const std::size_t n = g.vertices.size();
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = Eigen::Quaterniond(g.vertices[i].T_world.rotation()).normalized();
    t[i] = g.vertices[i].T_world.translation();
  }
  OptimiseResult out;
  ceres::Problem problem;
  bool anyPrior = false;
  std::vector<std::size_t> used;  // loop edges in the problem, with their residual blocks
  std::vector<ceres::ResidualBlockId> usedBlocks;
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    const GraphEdge& e = g.edges[k];
    if (e.from >= n || e.to >= n)
      return makeError(ErrorCode::InvalidInput, "edge " + std::to_string(k) + " names a missing vertex");
    ceres::LossFunction* loss = nullptr;
    if (e.kind == EdgeKind::LoopClosure) {
      LoopEdgeReport rep;
      rep.label = e.label;
      if (e.navigationCovariance) {
        const Eigen::Isometry3d Znav = g.vertices[e.from].T_world.inverse() * g.vertices[e.to].T_world;
        const Vector6d xi = logSE3(e.T_from_to.inverse() * Znav);
        const Matrix6d C = informationFromCovariance(e.information) + *e.navigationCovariance;
        rep.innovationChi2 = xi.dot(C.ldlt().solve(xi));
        rep.gated = s.gateChi2 > 0.0 && rep.innovationChi2 > s.gateChi2;
      }
      out.loops.push_back(rep);
      if (rep.gated) continue;
      loss = makeLoss(s.loss, s.lossScale);
    }
    auto id =
        problem.AddResidualBlock(RelativePoseCost::create(e.T_from_to, e.information), loss, q[e.from].coeffs().data(),
                                 t[e.from].data(), q[e.to].coeffs().data(), t[e.to].data());
    if (e.kind == EdgeKind::LoopClosure) used.push_back(out.loops.size() - 1), usedBlocks.push_back(id);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const GraphVertex& v = g.vertices[i];
    if (!problem.HasParameterBlock(t[i].data())) {
      problem.AddParameterBlock(q[i].coeffs().data(), 4);
      problem.AddParameterBlock(t[i].data(), 3);
    }
    problem.SetManifold(q[i].coeffs().data(), new ceres::EigenQuaternionManifold);
    if (v.positionPrior) {
      anyPrior = true;
      problem.AddResidualBlock(PositionPriorCost::create(*v.positionPrior, v.positionPriorCovariance), nullptr,
                               t[i].data());
    }
  }
  if (!anyPrior) {
    // The gauge: without absolute priors only relative poses are observed; keep the first fixed.
    problem.SetParameterBlockConstant(q[0].coeffs().data());
    problem.SetParameterBlockConstant(t[0].data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = std::max(1, s.maxIterations);
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  CancelCallback callback(cancel);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "pose-graph optimisation cancelled");
  if (!summary.IsSolutionUsable())
    return makeError(ErrorCode::Internal, "pose-graph optimisation failed: " + summary.message);
  out.initialCost = summary.initial_cost;
  out.finalCost = summary.final_cost;
  out.iterations = int(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.BriefReport();
  out.T_world.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.T_world[i] = Eigen::Isometry3d::Identity();
    out.T_world[i].linear() = q[i].normalized().toRotationMatrix();
    out.T_world[i].translation() = t[i];
  }
  std::size_t li = 0;
  for (const auto& e : g.edges) {
    if (e.kind != EdgeKind::LoopClosure) continue;
    LoopEdgeReport& rep = out.loops[li++];
    rep.residualSigmas = whitenedNorm(e, out.T_world[e.from], out.T_world[e.to]);
    if (rep.gated) {
      rep.weight = 0.0;
    } else if (s.loss != RobustLoss::None) {
      double rho[3];
      std::unique_ptr<ceres::LossFunction> loss(makeLoss(s.loss, s.lossScale));
      loss->Evaluate(rep.residualSigmas * rep.residualSigmas, rho);
      rep.weight = rho[1];
    }
  }
  out.elapsedMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

TrajectoryError trajectoryError(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& truth,
                                bool alignFirst) {
  TrajectoryError e;
  const std::size_t n = std::min(est.size(), truth.size());
  if (n == 0) return e;
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();  // T_true_est
  if (alignFirst && n >= 3) {
    std::vector<Eigen::Vector3d> a, b;
    for (std::size_t i = 0; i < n; ++i) a.push_back(est[i].translation()), b.push_back(truth[i].translation());
    A = weightedRigidFit(a, b);
  }
  double sum = 0.0, sum2 = 0.0, rot = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3d T = A * est[i];
    const double d = (T.translation() - truth[i].translation()).norm();
    const double r = rotationAngleDeg(T.rotation(), truth[i].rotation());
    sum += d, sum2 += d * d, rot += r;
    e.maxTranslationM = std::max(e.maxTranslationM, d);
    e.maxRotationDeg = std::max(e.maxRotationDeg, r);
  }
  e.poses = n;
  e.meanTranslationM = sum / double(n);
  e.rmsTranslationM = std::sqrt(sum2 / double(n));
  e.meanRotationDeg = rot / double(n);
  return e;
}

}  // namespace loopscope::core
