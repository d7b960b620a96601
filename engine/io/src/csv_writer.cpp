#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "triaxlab/io/writers.h"

namespace triaxlab::io {

void writeMeasurementsCsv(const std::string& path, const std::vector<Measurement>& rows) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << "eps_a_pct,q_kPa,eps_v_pct,p_kPa,sigma1_kPa,sigma3_kPa,time_s,step,coordination,unbalanced,"
           "kinetic_J,inertial,porosity,sxx_particle_kPa,syy_particle_kPa,szz_particle_kPa";
    const std::size_t segments = rows.empty() ? 0 : rows.front().segmentSigma3.size();
    if (segments > 1)
        for (std::size_t s = 0; s < segments; ++s) out << ",sigma3_seg" << s << "_kPa";
    out << "\n" << std::setprecision(8);
    for (const Measurement& m : rows) {
        out << 100 * m.axialStrain << ',' << m.q / 1e3 << ',' << 100 * m.volumetricStrain << ',' << m.p / 1e3 << ','
            << m.sigma1 / 1e3 << ',' << m.sigma3 / 1e3 << ',' << m.time << ',' << m.step << ',' << m.coordination << ','
            << m.unbalanced << ',' << m.kineticEnergy << ',' << m.inertialNumber << ',' << m.porosity << ','
            << m.particleStress[0] / 1e3 << ',' << m.particleStress[1] / 1e3 << ',' << m.particleStress[2] / 1e3;
        if (segments > 1)
            for (double s : m.segmentSigma3) out << ',' << s / 1e3;
        out << "\n";
    }
    if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace triaxlab::io
