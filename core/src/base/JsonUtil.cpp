#include "base/JsonUtil.hpp"

#include <algorithm>
#include <cctype>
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
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    why = "the bottom row of a 4x4 pose must be [0, 0, 0, 1]";
    return std::nullopt;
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

json parseEdited(const std::string& text) {
  return json::parse(text, nullptr, true, /*ignore_comments=*/true);
}

std::string closestName(const std::string& name, const std::vector<std::string>& known) {
  const auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string a = lower(name);
  std::string best;
  std::size_t bestCost = std::max<std::size_t>(1, std::min<std::size_t>(3, a.size() / 2)) + 1;
  for (const auto& candidate : known) {
    const std::string b = lower(candidate);
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[b.size()] < bestCost) {
      bestCost = row[b.size()];
      best = candidate;
    }
  }
  return best;
}

Status checkKnownKeys(const json& object, const std::vector<std::string>& known, const std::string& where) {
  if (!object.is_object()) return makeError(ErrorCode::InvalidInput, where + " must be a JSON object");
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
    const std::string guess = closestName(it.key(), known);
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    return makeError(ErrorCode::InvalidInput, where + ": unknown key '" + it.key() + "'" +
                                                  (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                                                  "; valid keys: " + list);
  }
  return Status::ok();
}

}  // namespace loopscope::core::json_util
