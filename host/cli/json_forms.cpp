#include "json_forms.h"

#include "mesh/simplify.h"

namespace aof {

nlohmann::ordered_json statsJson(const ErrorStats& s) {
  return {{"points", s.count}, {"meanReferenceAo", s.meanReference}, {"mae", s.mae}, {"rmse", s.rmse}, {"p95", s.p95},
          {"max", s.max}, {"bias", s.bias}};
}

nlohmann::json simplifyTargetJson(std::uint32_t target) {
  if (target == kSimplifyToResolution) return "auto";
  return target;
}

}  // namespace aof
