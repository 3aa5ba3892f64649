// Internal: the JSON forms several commands print (--json), one definition each.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include <aof/eval.h>

namespace aof {

// {points, meanReferenceAo, mae, rmse, p95, max}
nlohmann::ordered_json statsJson(const ErrorStats& stats);

// A simplifyTriangles setting: the triangle count, or "auto" (kSimplifyToResolution).
nlohmann::json simplifyTargetJson(std::uint32_t target);

}  // namespace aof
