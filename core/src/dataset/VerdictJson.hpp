#pragma once
// Private to core: a loop closure verdict as manifest JSON.
#include <optional>
#include <string>

#include "base/JsonUtil.hpp"
#include "loopscope/core/dataset/LoopVerdict.hpp"

namespace loopscope::core {

json_util::json verdictToJson(const LoopVerdict& v);
/// nullopt and `why` set when a field is missing or of the wrong type.
std::optional<LoopVerdict> verdictFromJson(const json_util::json& j, std::string& why);

}  // namespace loopscope::core
