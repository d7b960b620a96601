#pragma once
// A PNG written whole or not at all: encoded in memory, then written by io::AtomicFile (an
// earlier plot survives a failed save; a reader never sees half a file).
#include <QBuffer>
#include <QImage>
#include <QString>
#include <exception>
#include <string_view>

#include "triaxlab/io/files.h"

namespace triaxlab::plots {

inline bool saveImageAtomically(const QImage& image, const QString& path) {
    if (image.isNull() || path.isEmpty()) return false;
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    if (!image.save(&buffer, "PNG")) return false;
    try {
        io::writeFileAtomically(path.toStdString(), std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
    } catch (const std::exception&) {
        return false;
    }
    return true;
}

}  // namespace triaxlab::plots
