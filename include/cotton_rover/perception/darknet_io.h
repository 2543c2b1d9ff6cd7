#pragma once
/// @file darknet_io.h
/// Darknet model files: the few facts of a `.cfg` the detector needs (input size, classes), the
/// `.names` list, and a `.weights` writer (tests, model export).
///
/// `.weights` layout (little-endian): int32 major, minor, revision; then `seen` as uint64 when
/// major * 10 + minor >= 2, else as int32; then per [convolutional] section in cfg order: with
/// batch_normalize=1 the BN beta (= bias), gamma (scale), running mean, running variance, each
/// `filters` float32, else the bias; then the kernel, filters x channels x size x size float32.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace cotton_rover {
namespace perception {

/// What the detector reads from a darknet cfg.
struct DarknetCfgInfo {
  int width = 0, height = 0, channels = 0;  ///< [net] section (0 when absent)
  std::vector<int> yolo_classes;            ///< `classes` of every [yolo] / [region] section
  int convolutional_layers = 0;
  /// float32 values the .weights file must hold after its header (-1 when a layer type the
  /// count does not know makes it unknown).
  int64_t weight_floats = -1;
  /// Learned parameters: weight_floats less the batch-norm running means and variances (what a
  /// training framework counts); -1 when weight_floats is.
  int64_t parameters = -1;
};

/// Parse cfg text (comments with '#' or ';', spaces around '=' allowed).
DarknetCfgInfo parseDarknetCfg(const std::string& text);
/// Read and parse a cfg file; throws std::runtime_error naming the file when unreadable.
DarknetCfgInfo readDarknetCfg(const std::string& path);

/// Size of the .weights header [bytes] from its first 12 bytes (20 or 16), or -1.
int64_t darknetWeightsHeaderBytes(const std::string& path);

/// Class names, one per line (trailing spaces and empty lines dropped); throws
/// std::runtime_error naming the file when unreadable.
std::vector<std::string> readClassNames(const std::string& path);

/// Parameters of one convolutional layer for writeDarknetWeights().
struct DarknetConvWeights {
  std::vector<float> bias;      ///< `filters` values (BN beta when batch-normalised)
  std::vector<float> bn_scale;  ///< gamma; empty = no batch normalisation
  std::vector<float> bn_mean;   ///< running mean (with bn_scale)
  std::vector<float> bn_var;    ///< running variance (with bn_scale)
  std::vector<float> kernel;    ///< filters x channels x size x size, row-major
};

/// Write a `.weights` stream (version 0.2.0 with a 64-bit `seen`).  Returns false on a stream
/// error or when a layer's BN vectors do not all match its bias size.
bool writeDarknetWeights(std::ostream& out, const std::vector<DarknetConvWeights>& layers,
                         uint64_t seen = 0);
/// Same, to a file.
bool writeDarknetWeightsFile(const std::string& path, const std::vector<DarknetConvWeights>& layers,
                             uint64_t seen = 0);

}  // namespace perception
}  // namespace cotton_rover
