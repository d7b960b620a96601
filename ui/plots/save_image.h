#pragma once
// A PNG written whole or not at all: saved beside its target under a temporary name, then
// renamed over it (an earlier plot survives a failed save; a reader never sees half a file).
#include <QImage>
#include <QString>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace triaxlab::plots {

inline bool saveImageAtomically(const QImage& image, const QString& path) {
    if (image.isNull() || path.isEmpty()) return false;
    const QString temporary = path + ".tmp-" + QString::number(::getpid()) + ".png";
    std::error_code ec;
    if (!image.save(temporary, "PNG")) {
        std::filesystem::remove(temporary.toStdString(), ec);
        return false;
    }
    std::filesystem::rename(temporary.toStdString(), path.toStdString(), ec);
    if (ec) std::filesystem::remove(temporary.toStdString(), ec);
    return !ec;
}

}  // namespace triaxlab::plots
