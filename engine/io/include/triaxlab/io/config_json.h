#pragma once
// JSON configuration documents: reading with field-level errors (file, line, field), `--set`
// overrides, writing back, and a stable hash for caching.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/config.h"

namespace triaxlab::io {

/// Reads a config file, applies `overrides` ("path.to.field=value", value as JSON or plain
/// text), checks types, ranges and unknown fields, then validate(). Throws ConfigError whose
/// message starts with "FILE:LINE: field: ".
SimulationConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});
/// Same from text already in memory; `source` names it in messages.
SimulationConfig parseConfig(const std::string& text, const std::string& source,
                             const std::vector<std::string>& overrides = {});
nlohmann::json toJson(const SimulationConfig& config);
/// 16 hex digits identifying the configuration: FNV-1a of the canonical JSON of the fields
/// that differ from their defaults (so adding a field with a neutral default keeps hashes) and
/// the simulation revision. The engine that computed a stored result is recorded beside it
/// (sweep.h: engineIdentity) and checked where a result is reused.
std::string configHash(const SimulationConfig& config);
/// Deepest nesting of objects and arrays a document may have.
inline constexpr std::size_t kMaxJsonDepth = 64;
/// Largest configuration file [bytes].
inline constexpr std::uintmax_t kMaxConfigBytes = 16ull << 20;
/// A JSON document; a syntax error, a key given twice in one object or nesting deeper than
/// kMaxJsonDepth throws ConfigError "SOURCE:LINE: ...".
nlohmann::json parseJsonDocument(const std::string& text, const std::string& source);
/// A JSON library error's message without the library's "[json.exception...]" prefix.
std::string jsonMessage(const std::exception& e);
/// The JSON pointer of a dotted field path ("material.friction" -> /material/friction).
nlohmann::json::json_pointer fieldPointer(const std::string& dotted);
/// The shortest text that reads back to the same double (for a `--set path=value`); "nan"
/// for a value that is not finite.
std::string exactNumber(double v);
/// The value of a `--set path=value`: JSON when it parses, else plain text ("segmented").
nlohmann::json parseOverrideValue(const std::string& text);
/// One line per field: path, unit, range, default, help (for `triaxlab-cli params`).
std::string describeFields();

}  // namespace triaxlab::io
