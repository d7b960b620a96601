#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "triaxlab/io/files.h"
#include "triaxlab/io/writers.h"

namespace triaxlab::io {

void writeMeasurementsCsv(const std::string& path, const std::vector<Measurement>& rows,
                          const std::vector<std::pair<std::string, std::string>>& metadata) {
    AtomicFile file(path);
    std::ostream& out = file.stream();
    for (const auto& [key, value] : metadata) out << "# " << key << ": " << value << "\n";
    out << "eps_a_pct,q_kPa,eps_v_pct,p_kPa,sigma1_kPa,sigma3_kPa,time_s,step,coordination,unbalanced,"
           "kinetic_J,inertial,porosity,sxx_particle_kPa,syy_particle_kPa,szz_particle_kPa,localisation_index,"
           "band_contrast,band_inclination_deg,band_thickness_mm,eps_a_walls_pct,eps_v_walls_pct";
    const std::size_t segments = rows.empty() ? 0 : rows.front().segmentSigma3.size();
    if (segments > 1)
        for (std::size_t s = 0; s < segments; ++s) out << ",sigma3_seg" << s << "_kPa";
    out << "\n" << std::setprecision(8);
    for (const Measurement& m : rows) {
        out << 100 * m.axialStrain << ',' << m.q / 1e3 << ',' << 100 * m.volumetricStrain << ',' << m.p / 1e3 << ','
            << m.sigma1 / 1e3 << ',' << m.sigma3 / 1e3 << ',' << m.time << ',' << m.step << ',' << m.coordination << ','
            << m.unbalanced << ',' << m.kineticEnergy << ',' << m.inertialNumber << ',' << m.porosity << ','
            << m.particleStress[0] / 1e3 << ',' << m.particleStress[1] / 1e3 << ',' << m.particleStress[2] / 1e3 << ','
            << m.band.localisationIndex << ',' << m.band.contrast << ',' << m.band.inclination_deg << ',' << 1e3 * m.band.thickness
            << ',' << 100 * m.wallAxialStrain << ',' << 100 * m.wallVolumetricStrain;
        if (segments > 1)
            for (double s : m.segmentSigma3) out << ',' << s / 1e3;
        out << "\n";
    }
    file.commit();
}

std::vector<Measurement> readMeasurementsCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::string line;
    int headerLine = 0;
    do {
        ++headerLine;
        if (!std::getline(in, line)) throw std::runtime_error(path + ":" + std::to_string(headerLine) + ": no header line");
    } while (line.empty() || line[0] == '#');
    std::vector<std::string> header;
    {
        std::stringstream ss(line);
        for (std::string h; std::getline(ss, h, ',');) header.push_back(h);
    }
    auto find = [&](const std::string& name) {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return static_cast<int>(k);
        return -1;
    };
    auto column = [&](const std::string& name) {
        const int k = find(name);
        if (k < 0) throw std::runtime_error(path + ":" + std::to_string(headerLine) + ": no column '" + name + "'");
        return k;
    };
    const int ea = column("eps_a_pct"), q = column("q_kPa"), ev = column("eps_v_pct"), pp = column("p_kPa"),
              s1 = column("sigma1_kPa"), s3 = column("sigma3_kPa"), t = column("time_s"), st = column("step");
    // Band columns are optional: runs written before they existed still open.
    const int li = find("localisation_index"), bi = find("band_inclination_deg"), bc = find("band_contrast");
    const int wa = find("eps_a_walls_pct"), wv = find("eps_v_walls_pct"), po = find("porosity");
    std::vector<Measurement> rows;
    for (int number = headerLine + 1; std::getline(in, line); ++number) {
        if (line.empty()) continue;
        std::vector<double> v;
        std::stringstream ss(line);
        for (std::string cell; std::getline(ss, cell, ',');) {
            try {
                v.push_back(std::stod(cell));
            } catch (const std::exception&) {
                throw std::runtime_error(path + ":" + std::to_string(number) + ": column " + header.at(std::min(v.size(), header.size() - 1)) +
                                         ": '" + cell + "' is not a number");
            }
        }
        if (v.size() != header.size())
            throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(v.size()) + " values for " +
                                     std::to_string(header.size()) + " columns");
        Measurement m;
        m.axialStrain = v[ea] / 100;
        m.q = 1e3 * v[q];
        m.volumetricStrain = v[ev] / 100;
        m.p = 1e3 * v[pp];
        m.sigma1 = 1e3 * v[s1];
        m.sigma3 = 1e3 * v[s3];
        m.time = v[t];
        m.step = static_cast<std::int64_t>(v[st]);
        if (li >= 0) m.band.localisationIndex = v[li];
        if (bi >= 0) m.band.inclination_deg = v[bi];
        if (bc >= 0) m.band.contrast = v[bc];
        if (wa >= 0) m.wallAxialStrain = v[wa] / 100;
        if (wv >= 0) m.wallVolumetricStrain = v[wv] / 100;
        if (po >= 0) m.porosity = v[po];
        rows.push_back(m);
    }
    return rows;
}

}  // namespace triaxlab::io
