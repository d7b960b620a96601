#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/version.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <type_traits>

namespace triaxlab::io {
using nlohmann::json;

json::json_pointer fieldPointer(const std::string& dotted) {
    std::string p;
    std::stringstream ss(dotted);
    for (std::string part; std::getline(ss, part, '.');) p += "/" + part;
    return json::json_pointer(p);
}

namespace {
// Fields that were renamed: the error says what they are called now.
const std::map<std::string, std::string>& renamedFields() {
    static const std::map<std::string, std::string> renamed{
        {"protocol.consolidation_friction",
         "protocol.preparation_friction (with protocol.preparation = \"friction\" for a fixed friction; the default "
         "searches the friction that gives specimen.porosity at the start of shearing)"}};
    return renamed;
}
}  // namespace

namespace {

// nlohmann keeps no line numbers: find the key's line by walking the path's names in order.
int lineOfField(const std::string& text, const std::string& dotted) {
    std::size_t pos = 0;
    std::stringstream ss(dotted);
    for (std::string part; std::getline(ss, part, '.');) {
        const std::size_t at = text.find("\"" + part + "\"", pos);
        if (at == std::string::npos) return 0;
        pos = at;
    }
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string describe(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

struct Binder {
    const json& doc;
    std::set<std::string>& known;

    void checkRange(const FieldSpec& f, double v) const {
        if (!std::isfinite(v)) throw ConfigError(f.path, "must be a finite number");
        if (v < f.min || v > f.max)
            throw ConfigError(f.path, describe(v) + " is outside the range [" + describe(f.min) + ", " + describe(f.max) +
                                          "]" + (std::string(f.unit).empty() || std::string(f.unit) == "-" ? "" : " " + std::string(f.unit)));
    }
    template <class T>
    void operator()(const FieldSpec& f, T& ref) const {
        known.insert(f.path);
        const auto ptr = fieldPointer(f.path);
        if (!doc.contains(ptr)) return;
        const json& v = doc.at(ptr);
        if constexpr (std::is_same_v<T, std::string>) {
            if (!v.is_string()) throw ConfigError(f.path, "must be text, got " + v.dump());
            ref = v.get<std::string>();
            if (!f.choices.empty() && std::find(f.choices.begin(), f.choices.end(), ref) == f.choices.end()) {
                std::string all;
                for (const auto& c : f.choices) all += (all.empty() ? "" : ", ") + c;
                throw ConfigError(f.path, "'" + ref + "' is not one of: " + all);
            }
        } else if constexpr (std::is_same_v<T, bool>) {
            if (!v.is_boolean()) throw ConfigError(f.path, "must be true or false, got " + v.dump());
            ref = v.get<bool>();
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            if (!v.is_array())
                throw ConfigError(f.path, "must be a list of numbers, got " + v.dump() +
                                              (v.is_number() ? " (one value is a list of one: [" + v.dump() + "])" : ""));
            ref.clear();
            for (std::size_t k = 0; k < v.size(); ++k) {
                if (!v[k].is_number()) throw ConfigError(f.path, "entry " + std::to_string(k) + " is not a number: " + v[k].dump());
                try {
                    checkRange(f, v[k].get<double>());
                } catch (const ConfigError& e) {
                    throw ConfigError(f.path, "entry " + std::to_string(k) + ": " + std::string(e.what()).substr(std::strlen(f.path) + 2));
                }
                ref.push_back(v[k].get<double>());
            }
        } else if constexpr (std::is_integral_v<T>) {
            if (!v.is_number())
                throw ConfigError(f.path, "must be a whole number, got " + v.dump() + (v.is_string() && !std::isfinite(std::strtod(v.get<std::string>().c_str(), nullptr)) ? " (not a finite number)" : ""));
            const double d = v.get<double>();
            if (d != std::floor(d)) throw ConfigError(f.path, "must be a whole number, got " + v.dump());
            checkRange(f, d);
            ref = static_cast<T>(d);
        } else {
            if (!v.is_number())
                throw ConfigError(f.path, "must be a number, got " + v.dump() + (v.is_string() && !std::isfinite(std::strtod(v.get<std::string>().c_str(), nullptr)) ? " (not a finite number)" : ""));
            checkRange(f, v.get<double>());
            ref = v.get<double>();
        }
    }
};

void collectLeaves(const json& node, const std::string& prefix, std::vector<std::string>& out) {
    if (node.is_object()) {
        for (auto it = node.begin(); it != node.end(); ++it) {
            // "material.friction": 0.5 would read as the field but is a key of its own.
            if (it.key().find('.') != std::string::npos) throw ConfigError::located(prefix, it.key());
            collectLeaves(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
        }
    } else {
        out.push_back(prefix);
    }
}


}  // namespace

namespace {

// A pass over the text before nlohmann parses it, for what nlohmann lets through: a key that
// appears twice in one object (nlohmann keeps the last) and nesting deep enough to exhaust
// memory in the readers that walk the document. It follows only strings, brackets and colons;
// a syntax error is left for the parser to report.
void checkStructure(const std::string& text, const std::string& source) {
    struct Level {
        bool object;
        std::set<std::string> keys;
    };
    std::vector<Level> stack;
    int line = 1;
    std::string lastString;
    bool haveString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
        } else if (c == '"') {
            std::size_t j = i + 1;
            while (j < text.size() && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
            if (j >= text.size()) return;   // unterminated: the parser says where
            lastString.assign(text, i + 1, j - i - 1);
            if (lastString.find('\\') != std::string::npos) {   // "materi\u0061l" is "material"
                try {
                    lastString = json::parse("\"" + lastString + "\"").get<std::string>();
                } catch (const json::exception&) {
                    // a bad escape: the parser reports it
                }
            }
            haveString = true;
            i = j;
            continue;
        } else if (c == ':') {
            if (haveString && !stack.empty() && stack.back().object && lastString.empty())
                throw ConfigError("", source + ":" + std::to_string(line) + ": an empty key \"\" (every field has a name)");
            if (haveString && !stack.empty() && stack.back().object && !stack.back().keys.insert(lastString).second)
                throw ConfigError::located(lastString, source + ":" + std::to_string(line) + ": \"" + lastString +
                                                  "\" appears twice in one object (remove one: the reader does not pick one for you)");
        } else if (c == '{' || c == '[') {
            stack.push_back({c == '{', {}});
            if (stack.size() > kMaxJsonDepth)
                throw ConfigError("", source + ":" + std::to_string(line) + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        } else if (c == '}' || c == ']') {
            if (stack.empty()) return;
            stack.pop_back();
        }
        if (c != ' ' && c != '\t' && c != '\r' && c != '\n') haveString = false;
    }
}

// The dotted path of the key whose value is at `pos` ("specimen.seed"), by the same walk over
// strings, brackets and colons.
std::string pathAt(const std::string& text, std::size_t pos) {
    std::vector<std::string> keys;   // one per open object or array ("" for an array)
    std::string last;
    for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"') {
            std::size_t j = i + 1;
            while (j < text.size() && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
            last.assign(text, i + 1, std::min(j, text.size()) - i - 1);
            i = j;
        } else if (c == ':' && !keys.empty()) {
            keys.back() = last;
        } else if (c == '{' || c == '[') {
            keys.emplace_back();
        } else if ((c == '}' || c == ']') && !keys.empty()) {
            keys.pop_back();
        } else if (c == ',' && !keys.empty()) {
            keys.back().clear();
        }
    }
    std::string path;
    for (const std::string& k : keys)
        if (!k.empty()) path += (path.empty() ? "" : ".") + k;
    return path;
}

}  // namespace

std::string jsonMessage(const std::exception& e) {
    std::string what = e.what();
    if (what.rfind("[json.exception.", 0) == 0)
        if (const auto close = what.find("] "); close != std::string::npos) what.erase(0, close + 2);
    return what;
}

std::string exactNumber(double v) {
    if (!std::isfinite(v)) return "nan";
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

json parseJsonDocument(const std::string& text, const std::string& source) {
    checkStructure(text, source);
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        const std::size_t upto = std::min<std::size_t>(e.byte, text.size());
        const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n');
        throw ConfigError("", source + ":" + std::to_string(line) + ": not valid JSON: " + jsonMessage(e));
    } catch (const json::exception& e) {   // e.g. a number too large for a double: 1e999
        std::string where = source;
        const std::string what = e.what();
        if (const auto a = what.find('\''), b = what.rfind('\''); a != std::string::npos && b > a + 1) {
            const std::size_t at = text.find(what.substr(a + 1, b - a - 1));
            if (at != std::string::npos) {
                where += ":" + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
                if (const std::string field = pathAt(text, at); !field.empty()) where += ": " + field;
            }
        }
        throw ConfigError("", where + ": not valid JSON: " + jsonMessage(e));
    }
}

namespace {
// Whether `text` is valid UTF-8 (the JSON library refuses to write anything else).
bool isUtf8(const std::string& text) {
    try {
        (void)json(text).dump();
        return true;
    } catch (const json::type_error&) {
        return false;
    }
}
}  // namespace

json parseOverrideValue(const std::string& text) {
    try {
        return json::parse(text);
    } catch (const json::exception&) {
        return json(text);   // plain text, e.g. --set boundary.lateral=segmented (or 1e999: refused as not a number)
    }
}

SimulationConfig parseConfig(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
    json doc = parseJsonDocument(text, source);
    if (!doc.is_object()) throw ConfigError("", source + ":1: the document must be a JSON object");
    SimulationConfig config;
    std::set<std::string> known;
    visitFields(config, [&](const FieldSpec& f, auto&) { known.insert(f.path); });
    for (const std::string& o : overrides) {
        const auto eq = o.find('=');
        if (eq == std::string::npos || eq == 0) throw ConfigError("", "--set " + o + ": expected path.to.field=value");
        const std::string path = o.substr(0, eq);
        if (!isUtf8(o)) throw ConfigError("", "--set " + json(o).dump(-1, ' ', false, json::error_handler_t::replace) + ": not valid UTF-8 text");
        if (!known.count(path)) {
            if (const auto it = renamedFields().find(path); it != renamedFields().end())
                throw ConfigError(path, "--set " + o + ": renamed: " + it->second);
            throw ConfigError(path, "--set " + o + ": no such field (see `triaxlab-cli params`)");
        }
        try {
            doc[fieldPointer(path)] = parseOverrideValue(o.substr(eq + 1));
        } catch (const json::exception&) {
            throw ConfigError(path, source + ": --set " + o + ": the document holds a value where this field's section should be");
        }
    }
    std::set<std::string> overridden;
    for (const std::string& o : overrides) overridden.insert(o.substr(0, o.find('=')));
    auto where = [&](const std::string& field) {
        if (overridden.count(field)) return source + ": --set ";
        const int line = lineOfField(text, field);
        return source + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
    };
    std::vector<std::string> leaves;
    try {
        collectLeaves(doc, "", leaves);
    } catch (const ConfigError& e) {   // field(): the section, what(): the dotted key
        const std::string key = e.what();
        const std::size_t at = text.find("\"" + key + "\"");
        const int line = at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
        throw ConfigError::located(key, source + (line > 0 ? ":" + std::to_string(line) : "") + ": \"" + key + "\"" +
                                            (e.field().empty() ? "" : " in " + e.field()) +
                                            ": a key with a dot in it; nest the sections instead ({\"material\": {\"friction\": ...}})");
    }
    for (const std::string& leaf : leaves)
        if (!known.count(leaf) && leaf.rfind("_comment", 0) != 0 && leaf.find("._comment") == std::string::npos) {
            if (const auto it = renamedFields().find(leaf); it != renamedFields().end())
                throw ConfigError::located(leaf, where(leaf) + leaf + ": renamed: " + it->second);
            throw ConfigError::located(leaf, where(leaf) + leaf + ": unknown field (misspelt? see `triaxlab-cli params`)");
        }
    try {
        visitFields(config, Binder{doc, known});
        validate(config);
    } catch (const ConfigError& e) {
        throw ConfigError::located(e.field(), where(e.field()) + e.what());
    }
    return config;
}

SimulationConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
    return parseConfig(readInputFile(path, "configuration file", kMaxConfigBytes), path, overrides);
}

json toJson(const SimulationConfig& config) {
    json doc = json::object();
    SimulationConfig copy = config;
    visitFields(copy, [&](const FieldSpec& f, auto& ref) { doc[fieldPointer(f.path)] = ref; });
    return doc;
}

namespace {
// The engine's simulation revision, part of every hash: raise it when a change to the engine
// makes the same config simulate something else, so caches and sweep resumes do not return
// results of the old engine. 2: contact yield and lateral segments take over a consolidated
// elastic, rigid-walled specimen. 3: specimen.porosity is the state at shearing, reached by
// the preparation friction search; strains and porosity of the grain envelope. 4: the platens
// servo as a pair on their mean force; a consolidation that stalls fails early.
constexpr int kSimulationRevision = 4;
}  // namespace

std::string configHash(const SimulationConfig& config) {
    // Only the fields that differ from their defaults: a field added to the schema later, whose
    // default keeps the old behaviour, leaves every existing hash (and cache) valid.
    // Field by field (a list is one field: a shorter list differs).
    const json defaults = toJson(SimulationConfig{}), actual = toJson(config);
    json changed = json::object();
    changed["simulation_revision"] = kSimulationRevision;
    SimulationConfig walk;
    visitFields(walk, [&](const FieldSpec& f, auto&) {
        const json::json_pointer p = fieldPointer(f.path);
        if (actual[p] != defaults[p]) changed[f.path] = actual[p];
    });
    return digest(changed.dump());
}

std::string describeFields() {
    std::ostringstream out;
    SimulationConfig config;
    visitFields(config, [&](const FieldSpec& f, auto& ref) {
        out << std::left << std::setw(36) << f.path << " [" << f.unit << "] ";
        using T = std::decay_t<decltype(ref)>;
        if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) out << "range " << f.min << " .. " << f.max << ", ";
        if (!f.choices.empty()) {
            out << "one of";
            for (const auto& c : f.choices) out << " " << c;
            out << ", ";
        }
        out << "default " << json(ref).dump() << ": " << f.help << "\n";
    });
    return out.str();
}

}  // namespace triaxlab::io
