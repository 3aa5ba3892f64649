// Internal: the JSON forms several commands print (--json), one definition each.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include <aof/bake.h>
#include <aof/accuracy.h>

namespace aof {

// {points, meanReferenceAo, mae, rmse, p95, max}
nlohmann::ordered_json statsJson(const ErrorStats& stats);

// Every bake setting by its key (bake_settings_table.h): numbers; simplify a count or "auto";
// lod true or false; simplifier its name. Without batchPoints when onlyKey (what a field
// depends on: a field file records no more).
nlohmann::ordered_json bakeSettingsJson(const BakeSettings& settings, bool onlyKey = false);

}  // namespace aof
