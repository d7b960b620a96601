#pragma once
// The colour of each test (one per confining stress) in the lab's plots: the desktop lab's
// live plots and the CLI's run plots use the same, so a test keeps its colour in both.
#include <QColor>
#include <cstddef>
#include <iterator>

namespace triaxlab::plots {

inline QColor testColour(std::size_t k) {
    static const QColor colours[] = {QColor(0x1f77b4), QColor(0xd62728), QColor(0x2ca02c), QColor(0x9467bd),
                                     QColor(0xff7f0e), QColor(0x8c564b), QColor(0x17becf)};
    return colours[k % std::size(colours)];
}

}  // namespace triaxlab::plots
