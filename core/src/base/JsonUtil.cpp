#include "base/JsonUtil.hpp"

#include <cmath>

#include "loopscope/core/geometry/Se3.hpp"

namespace loopscope::core::json_util {

std::optional<Eigen::Isometry3d> poseFromJson(const json& j, std::string& why) {
  if (!j.is_array() || j.size() != 4) {
    why = "a pose must be a 4x4 array of numbers";
    return std::nullopt;
  }
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    const json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != 4) {
      why = "a pose must be a 4x4 array of numbers";
      return std::nullopt;
    }
    for (int c = 0; c < 4; ++c) {
      const json& v = row[static_cast<std::size_t>(c)];
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        why = "pose entries must be finite numbers";
        return std::nullopt;
      }
      M(r, c) = v.get<double>();
    }
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0.0) {
    why = "the rotation part of the pose is not a rotation matrix";
    return std::nullopt;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = projectToSO3(R);  // remove the rounding of the text representation
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

Status checkJsonDepth(const std::string& text, const std::string& origin) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;  // the escaped character, whatever it is
      else if (c == '"')
        inString = false;
      continue;
    }
    if (c == '"')
      inString = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        return makeError(ErrorCode::InvalidInput, origin + ": JSON nested more than " + std::to_string(kMaxJsonDepth) +
                                                      " levels deep (at byte " + std::to_string(i) +
                                                      "); no loopscope file is: is it corrupt?");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return Status::ok();
}

}  // namespace loopscope::core::json_util
