#pragma once
// Reading back the VTK XML PolyData files the lab writes (writers.h): the particle states and
// membranes of a run. The reader takes the subset of the format those files use (ascii and
// uncompressed base64 "binary" arrays, a UInt32 or UInt64 size header) and checks every
// element, attribute, count and number before it keeps anything, so a damaged or hostile file
// gets a ConfigError naming it and never a crash or an allocation the file cannot back.
// (VTK's own reader trusts the file's sizes and cell offsets: tests/fuzz/state_fuzz.cpp found
// files that crash it or make it allocate terabytes.)
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace triaxlab::io {

/// One DataArray: its values as doubles (integers up to 2^53 are exact), in file order.
struct VtpArray {
    int components = 1;
    std::vector<double> values;
    std::size_t tuples() const { return values.size() / static_cast<std::size_t>(components); }
};

/// A PolyData file with one piece. Arrays are keyed by their Name within their section.
struct VtpDocument {
    std::size_t points = 0;                         ///< NumberOfPoints of the piece
    std::map<std::string, VtpArray> fieldData;      ///< <FieldData>
    std::map<std::string, VtpArray> pointData;      ///< <PointData>
    VtpArray positions;                             ///< <Points>: 3 components
    std::map<std::string, VtpArray> polys;          ///< <Polys>: connectivity, offsets
};

/// Reads `path` (at most `maxBytes`); `what` names the file's role in messages.
VtpDocument readVtp(const std::string& path, const char* what, std::uintmax_t maxBytes);

}  // namespace triaxlab::io
