// Frames out of the simulator: the normalisation the policy uses and PNG writing.
#pragma once
#include <string>
#include <vector>

namespace pinpoint {

// The policy's image normalisation: per-frame standardisation, out = (in - mean) / max(std, 1e-3)
// (removes exposure and albedo scale; a blank frame stays all zero). n = pixel count.
void standardise_frame(const float* in, int n, float* out);

// Writes a size x size frame (values in [0, 1], row 0 = top) as an 8-bit grayscale PNG,
// each pixel replicated `scale` x `scale` times (nearest neighbour, so tiny frames are
// viewable). Creates no folders; throws InputError naming the path when writing fails.
void write_png(const std::string& path, const float* pixels, int size, int scale = 1);
inline void write_png(const std::string& path, const std::vector<float>& pixels, int size, int scale = 1) {
  write_png(path, pixels.data(), size, scale);
}

}  // namespace pinpoint
