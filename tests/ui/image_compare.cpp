// image_compare TEST.png REFERENCE.png MAX_MEAN_DIFF: exits 0 when the images have the same
// size, TEST is not blank (grey-level standard deviation > 8) and the mean absolute channel
// difference is at most MAX_MEAN_DIFF (0-255).
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: image_compare TEST.png REFERENCE.png MAX_MEAN_DIFF\n");
        return 2;
    }
    vtkNew<vtkPNGReader> a, b;
    for (auto [reader, path] : {std::pair{a.Get(), argv[1]}, std::pair{b.Get(), argv[2]}}) {
        if (!reader->CanReadFile(path)) {
            std::fprintf(stderr, "%s: not a PNG\n", path);
            return 2;
        }
        reader->SetFileName(path);
        reader->Update();
    }
    vtkImageData* x = a->GetOutput();
    vtkImageData* y = b->GetOutput();
    int dx[3], dy[3];
    x->GetDimensions(dx);
    y->GetDimensions(dy);
    if (dx[0] != dy[0] || dx[1] != dy[1]) {
        std::fprintf(stderr, "size %dx%d differs from the reference %dx%d\n", dx[0], dx[1], dy[0], dy[1]);
        return 1;
    }
    const int cx = x->GetNumberOfScalarComponents(), cy = y->GetNumberOfScalarComponents();
    const int channels = std::min(std::min(cx, cy), 3);
    double diff = 0, sum = 0, sum2 = 0;
    const long pixels = long(dx[0]) * dx[1];
    for (int j = 0; j < dx[1]; ++j)
        for (int i = 0; i < dx[0]; ++i) {
            double grey = 0;
            for (int c = 0; c < channels; ++c) {
                const double u = x->GetScalarComponentAsDouble(i, j, 0, c), v = y->GetScalarComponentAsDouble(i, j, 0, c);
                diff += std::abs(u - v);
                grey += u / channels;
            }
            sum += grey;
            sum2 += grey * grey;
        }
    diff /= double(pixels) * channels;
    const double mean = sum / pixels, sd = std::sqrt(std::max(0.0, sum2 / pixels - mean * mean));
    std::printf("mean absolute difference %.3f (limit %s), grey level sd %.2f\n", diff, argv[3], sd);
    if (sd < 8) {
        std::fprintf(stderr, "the image is blank\n");
        return 1;
    }
    return diff <= std::atof(argv[3]) ? 0 : 1;
}
