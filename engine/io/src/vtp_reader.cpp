#include "triaxlab/io/vtp_reader.h"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/io/files.h"

namespace triaxlab::io {
namespace {

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

struct Tag {
    std::string element;
    bool closing = false;
    bool selfClosing = false;
    std::map<std::string, std::string> attributes;
    const std::string* attribute(const char* name) const {
        const auto it = attributes.find(name);
        return it == attributes.end() ? nullptr : &it->second;
    }
};

class Reader {
public:
    Reader(const std::string& path, const char* what) : m_path(path), m_what(what) {}

    ConfigError refuse(const std::string& message) const {
        return ConfigError("", m_path + ": " + message + " (not a " + m_what + " written by triaxlab-cli run, or damaged)");
    }

    Tag parseTag(const std::string& text) const {
        if (text.size() > 65536) throw refuse("a tag longer than 64 KiB");
        Tag tag;
        std::size_t at = 0;
        if (!text.empty() && text[0] == '/') tag.closing = true, at = 1;
        if (!text.empty() && text.back() == '/') tag.selfClosing = true;
        const std::size_t end = text.find_first_of(" \t\r\n/", at);
        tag.element = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
        if (tag.element.empty()) throw refuse("an element without a name");
        for (at = end; at != std::string::npos && at < text.size();) {
            at = text.find_first_not_of(" \t\r\n/", at);
            if (at == std::string::npos) break;
            const std::size_t eq = text.find('=', at);
            if (eq == std::string::npos || eq + 1 >= text.size() || (text[eq + 1] != '"' && text[eq + 1] != '\''))
                throw refuse("element <" + tag.element + ">: an attribute without a quoted value");
            const std::size_t close = text.find(text[eq + 1], eq + 2);
            if (close == std::string::npos) throw refuse("element <" + tag.element + ">: an attribute value without its closing quote");
            std::string name = text.substr(at, eq - at);
            while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
            if (!tag.attributes.emplace(name, text.substr(eq + 2, close - eq - 2)).second)
                throw refuse("element <" + tag.element + ">: attribute " + name + " given twice");
            at = close + 1;
        }
        return tag;
    }

    std::uint64_t wholeNumber(const Tag& tag, const char* name, std::uint64_t fallback, std::uint64_t most) const {
        const std::string* v = tag.attribute(name);
        if (!v) return fallback;
        if (v->empty() || v->size() > 18 || v->find_first_not_of("0123456789") != std::string::npos || std::stoull(*v) > most)
            throw refuse("element <" + tag.element + ">: " + name + " \"" + *v + "\" is not a whole number up to " + std::to_string(most));
        return std::stoull(*v);
    }

    // The values of one DataArray from the text that follows its tag.
    // `most`: the values the array may hold, so that memory stays in proportion to what the
    // file describes (a 2-byte "0 " must not become 8 bytes of double without a bound).
    VtpArray decode(const Tag& tag, const std::string& text, std::size_t headerBytes, std::size_t most) const {
        const std::string name = tag.attribute("Name") ? *tag.attribute("Name") : "";
        const std::string where = "array '" + name + "'";
        VtpArray array;
        array.components = static_cast<int>(wholeNumber(tag, "NumberOfComponents", 1, 1000));
        if (array.components < 1) throw refuse(where + ": NumberOfComponents 0");
        const std::string* type = tag.attribute("type");
        if (!type) throw refuse(where + " without a type");
        static const std::map<std::string, int> sizes = {{"Int8", 1},  {"UInt8", 1},  {"Int16", 2},   {"UInt16", 2},
                                                         {"Int32", 4}, {"UInt32", 4}, {"Float32", 4}, {"Int64", 8},
                                                         {"UInt64", 8}, {"Float64", 8}};
        const auto size = sizes.find(*type);
        if (size == sizes.end()) throw refuse(where + ": type '" + *type + "'");
        const std::string format = tag.attribute("format") ? *tag.attribute("format") : "ascii";
        if (format == "ascii") {
            const char* p = text.c_str();
            const char* end = p + text.size();
            while (true) {
                while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
                if (p >= end) break;
                // from_chars: '.' whatever the C locale (Qt sets it from the environment).
                double v = 0;
                const char* from = *p == '+' ? p + 1 : p;
                const auto [stop, error] = std::from_chars(from, end, v);
                if (error != std::errc() || stop == from || (stop < end && !std::isspace(static_cast<unsigned char>(*stop))))
                    throw refuse(where + ": '" + std::string(p, std::min<std::size_t>(20, static_cast<std::size_t>(end - p))) + "' is not a number");
                if (array.values.size() >= most) throw refuse(where + ": more than the " + std::to_string(most) + " values it can have");
                array.values.push_back(v);
                p = stop;
            }
        } else if (format == "binary") {
            std::vector<unsigned char> bytes;
            bytes.reserve(text.size() / 4 * 3 + 3);
            std::uint32_t group = 0;
            int digits = 0;
            bool padded = false;
            for (char c : text) {
                if (std::isspace(static_cast<unsigned char>(c))) continue;
                if (c == '=') {
                    padded = true;
                    continue;
                }
                const char* at = c != '\0' ? std::strchr(kBase64, c) : nullptr;
                if (!at || padded) throw refuse(where + ": not base64 data");
                group = (group << 6) | static_cast<std::uint32_t>(at - kBase64);
                if (++digits == 4) {
                    bytes.insert(bytes.end(), {static_cast<unsigned char>(group >> 16), static_cast<unsigned char>(group >> 8),
                                               static_cast<unsigned char>(group)});
                    group = 0, digits = 0;
                }
            }
            if (digits == 1) throw refuse(where + ": truncated base64 data");
            if (digits >= 2) bytes.push_back(static_cast<unsigned char>(group >> (6 * digits - 8)));
            if (digits == 3) bytes.push_back(static_cast<unsigned char>(group >> 2));
            if (bytes.size() < headerBytes) throw refuse(where + ": binary data without its size header");
            std::uint64_t count = 0;
            for (std::size_t k = 0; k < headerBytes; ++k) count |= std::uint64_t(bytes[k]) << (8 * k);
            if (count > bytes.size() - headerBytes) throw refuse(where + ": declares " + std::to_string(count) + " bytes, more than its data hold");
            const std::size_t width = static_cast<std::size_t>(size->second);
            if (count % width) throw refuse(where + ": " + std::to_string(count) + " bytes are not whole " + *type + " values");
            if (count / width > most) throw refuse(where + ": more than the " + std::to_string(most) + " values it can have");
            array.values.reserve(count / width);
            const Kind kind = (*type)[0] == 'F' ? Kind::Float : (*type)[0] == 'U' ? Kind::Unsigned : Kind::Signed;
            for (std::size_t at = headerBytes; at < headerBytes + count; at += width) {
                std::uint64_t raw = 0;
                for (std::size_t k = 0; k < width; ++k) raw |= std::uint64_t(bytes[at + k]) << (8 * k);
                array.values.push_back(value(kind, raw, width));
            }
        } else {
            throw refuse(where + ": format '" + format + "' (the lab writes ascii and uncompressed binary arrays)");
        }
        if (array.values.size() % static_cast<std::size_t>(array.components))
            throw refuse(where + ": " + std::to_string(array.values.size()) + " values are not whole tuples of " + std::to_string(array.components));
        if (tag.attribute("NumberOfTuples") && wholeNumber(tag, "NumberOfTuples", 0, std::numeric_limits<std::uint32_t>::max()) != array.tuples())
            throw refuse(where + ": NumberOfTuples " + *tag.attribute("NumberOfTuples") + " but " + std::to_string(array.tuples()) + " tuples");
        return array;
    }

    // What a binary value is, decided once per array (the type names are Float32/64, UInt8..64,
    // Int8..64).
    enum class Kind { Float, Unsigned, Signed };

    static double value(Kind kind, std::uint64_t raw, std::size_t width) {
        if (kind == Kind::Float && width == 8) {
            double d;
            std::memcpy(&d, &raw, 8);
            return d;
        }
        if (kind == Kind::Float) {
            const auto bits = static_cast<std::uint32_t>(raw);
            float f;
            std::memcpy(&f, &bits, 4);
            return f;
        }
        if (kind == Kind::Unsigned) return static_cast<double>(raw);
        const unsigned shift = static_cast<unsigned>(64 - 8 * width);   // sign-extend
        return static_cast<double>(static_cast<std::int64_t>(raw << shift) >> shift);
    }

private:
    std::string m_path;
    std::string m_what;
};

}  // namespace

VtpDocument readVtp(const std::string& path, const char* what, std::uintmax_t maxBytes) {
    checkInputFile(path, what, maxBytes);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError("", path + ": cannot open the " + std::string(what));
    Reader reader(path, what);
    VtpDocument doc;
    std::vector<std::string> open;          // the elements open at this point
    std::size_t headerBytes = 4, pieces = 0;
    bool sawFile = false, compressed = false, sawPoints = false;
    std::string data, raw;
    std::getline(in, data, '<');
    if (data.size() >= 3 && data.compare(0, 3, "\xEF\xBB\xBF") == 0) data.erase(0, 3);   // a UTF-8 byte order mark
    if (data.find_first_not_of(" \t\r\n") != std::string::npos || !in) throw ConfigError("", path + ": not a VTK XML file");
    while (std::getline(in, raw, '>')) {
        if (in.eof()) throw reader.refuse("a tag without its closing '>'");
        std::getline(in, data, '<');
        if (raw.starts_with("?") || raw.starts_with("!")) continue;   // declaration, comment
        const Tag tag = reader.parseTag(raw);
        if (tag.closing) {
            if (open.empty() || open.back() != tag.element) throw reader.refuse("</" + tag.element + "> closes nothing open");
            open.pop_back();
            continue;
        }
        if (open.empty() && tag.element != "VTKFile") throw reader.refuse("the document is not a <VTKFile>");
        if (tag.element == "VTKFile") {
            if (sawFile) throw reader.refuse("a second <VTKFile>");
            sawFile = true;
            if (!tag.attribute("type") || *tag.attribute("type") != "PolyData") throw ConfigError("", path + ": not a VTK PolyData (.vtp) file");
            if (const std::string* order = tag.attribute("byte_order"); order && *order != "LittleEndian")
                throw reader.refuse("byte_order '" + *order + "'");
            if (const std::string* header = tag.attribute("header_type"); header && *header != "UInt32" && *header != "UInt64")
                throw reader.refuse("header_type '" + *header + "'");
            headerBytes = tag.attribute("header_type") && *tag.attribute("header_type") == "UInt64" ? 8 : 4;
            compressed = tag.attribute("compressor") != nullptr;   // VTK names one even for ascii files
        } else if (tag.element == "AppendedData") {
            throw reader.refuse("appended data (the lab writes ascii and base64 arrays)");
        } else if (tag.element == "Piece") {
            if (++pieces > 1) throw reader.refuse("more than one <Piece>");
            doc.points = reader.wholeNumber(tag, "NumberOfPoints", 0, std::numeric_limits<std::uint32_t>::max());
        } else if (tag.element == "DataArray" || tag.element == "Array") {
            const std::string section = open.empty() ? "" : open.back();
            std::map<std::string, VtpArray>* into = section == "FieldData" ? &doc.fieldData
                                                    : section == "PointData" ? &doc.pointData
                                                    : section == "Polys"     ? &doc.polys
                                                                             : nullptr;
            const std::string name = tag.attribute("Name") ? *tag.attribute("Name") : "";
            // Text arrays (ParaView may add some to the field data) are not the lab's: skipped.
            const bool isText = tag.attribute("type") && *tag.attribute("type") == "String";
            if (compressed && tag.attribute("format") && *tag.attribute("format") == "binary")
                throw reader.refuse("array '" + name + "': compressed data (the lab writes it uncompressed)");
            if ((into || section == "Points") && !isText) {
                // Field data are a few values per file; point arrays and cells are bounded by
                // the piece's points (at most 1000 components; a triangle mesh has fewer than 3
                // cells per node, of 3 ids each).
                const std::size_t most = section == "FieldData" ? 1000000 : 1000 * std::max<std::size_t>(doc.points, 1);
                VtpArray array = reader.decode(tag, tag.selfClosing ? std::string() : data, headerBytes, most);
                if (section == "Points") {
                    if (array.components != 3) throw reader.refuse("points with " + std::to_string(array.components) + " coordinates");
                    if (sawPoints) throw reader.refuse("a second array of points");
                    sawPoints = true;
                    doc.positions = std::move(array);
                } else if (!into->emplace(name, std::move(array)).second) {
                    throw reader.refuse(section + ": array '" + name + "' given twice");
                }
            }
        }
        if (!tag.selfClosing) open.push_back(tag.element);
        if (open.size() > 16) throw reader.refuse("elements nested deeper than 16");
    }
    if (!sawFile) throw ConfigError("", path + ": not a VTK PolyData (.vtp) file");
    if (!open.empty()) throw reader.refuse("<" + open.back() + "> is not closed (a truncated file?)");
    if (pieces != 1) throw reader.refuse("no <Piece>");
    if (doc.positions.tuples() != doc.points)
        throw reader.refuse("NumberOfPoints " + std::to_string(doc.points) + " but " + std::to_string(doc.positions.tuples()) + " positions");
    return doc;
}

}  // namespace triaxlab::io
